# Paper fig. 10: ternary 2:1.5:1 started large-near-base. The 1D model misses t < 1000; the
# paper restarts it from the DEM state at t = 1000 (dashed lines).
name: tern-2-lnb
figure: tern-2-lnb
description: ternary 2:1.5:1, 1/3 each, 25 deg, large near base
species:
  - {name: L, d: 2.0, fraction: 0.3333333333333333}
  - {name: M, d: 1.5, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: lnb
depth: 28
t_end: 5000
# 288 uniform cells instead of the default 224 refined towards the surface: the sharp
# large-near-base start keeps the y_com error grid-limited (it grows through the slow inversion,
# largest at t = 950-1000), and the interface crosses the whole depth: 1.2e-3 d_s against a
# 1152-cell rtol-1e-7 run instead of 4.1e-3, for 0.87 of the CPU of the code and defaults of #16's
# filing (0.45 s; `python3 benchmarks/continuum_grid.py config/scenes/tern-2-lnb.yaml default
# --ref-cells 1152`, `python3 benchmarks/continuum_speed.py --against d768c00 --scene tern-2-lnb
# --cells 288 --refinement 1`); refinement 2 at 288 cells: 1.9e-3; 576 cells at refinement 2:
# 4.0e-4, at 1.8x (README "Speed and accuracy")
model: {numerics: {cells: 288, surface_refinement: 1}}
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
# the base: two layers of spheres as large as the largest species, not the paper's single layer
# of d_s spheres, on which this layer (large spheres on the base) slid at 32 % of v_avg against
# the no-slip model's 2 % (the no-slip check, README "Verdicts"); 3 small seeds: the verdicts' DEM uncertainty
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4, restart_model_at: 1000, base_roughness: {d: 2.0, layers: 2.0},
      small: {restart_model_at: 200, seeds: [1, 2, 3]}}
