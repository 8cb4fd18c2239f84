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
output: {profile_times: [0, 200, 400, 500, 600, 800, 1000]}
# small variant: 12 x 12 base (4 large diameters), 30 d_s deep (at 15-22 d_s the settled 3:2:1
# layer does not flow at 25 deg), to t = 300
# the base: two layers of spheres as large as the largest species (as tern-2-lnb, where that removed
# the slip of the large spheres on the paper's d_s base; here not measured: the verdicts report it)
dem: {base: [100, 100], seeds: [1], mpi_ranks: 64, base_roughness: {d: 3.0, layers: 2.0},
      small: {base: [12, 12], depth: 30, t_end: 300}}
# beyond the paper: the DEM also against the model with the composition-dependent phi_max
compare: {phi_composition: true}
