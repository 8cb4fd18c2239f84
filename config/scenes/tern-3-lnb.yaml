# Paper figs. 13-14: ternary 3:2:1 started large-near-base: Rayleigh-Taylor-like spanwise bands
# (slices 20 d wide at z = 30, 60, 90 on the 100 d base). The small variant is too narrow for
# several bands; it shows whether z-variation appears at all.
name: tern-3-lnb
figure: tern-3-lnb
description: ternary 3:2:1, 1/3 each, 25 deg, large near base
species:
  - {name: L, d: 3.0, fraction: 0.3333333333333333}
  - {name: M, d: 2.0, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: lnb
depth: 50
t_end: 1000
# 288 uniform cells instead of the default 224 refined towards the surface: the sharp
# large-near-base start keeps the y_com error grid-limited (it grows through the slow inversion,
# largest at t = 950-1000), and the interface crosses the whole depth: 2.5e-3 d_s against a
# 1152-cell rtol-1e-7 run instead of 7.6e-3, for 0.83 of the CPU of the code and defaults of #16's
# filing (0.32 s; `python3 benchmarks/continuum_grid.py config/scenes/tern-3-lnb.yaml default
# --ref-cells 1152`, `python3 benchmarks/continuum_speed.py --against d768c00 --scene tern-3-lnb
# --cells 288 --refinement 1`); refinement 2 at 288 cells: 3.5e-3; 576 cells at refinement 2:
# 7.3e-4 (README "Speed and accuracy")
model: {numerics: {cells: 288, surface_refinement: 1}}
output: {profile_times: [0, 200, 400, 500, 600, 800, 1000]}
# small variant: 12 x 12 base (4 large diameters), 30 d_s deep (at 15-22 d_s the settled 3:2:1
# layer does not flow at 25 deg), to t = 300
# the base: two layers of spheres as large as the largest species (as tern-2-lnb, where that removed
# the slip of the large spheres on the paper's d_s base; here not measured: the verdicts report it)
dem: {base: [100, 100], seeds: [1], mpi_ranks: 64, base_roughness: {d: 3.0, layers: 2.0},
      small: {base: [12, 12], depth: 30, t_end: 300}}
# beyond the paper: the DEM also against the model with the composition-dependent phi_max
compare: {phi_composition: true}
