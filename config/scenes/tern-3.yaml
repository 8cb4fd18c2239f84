# Paper figs. 11-12: ternary 3:2:1 (large size ratio), 100 x 100 base, ~50 d deep.
name: tern-3
figure: tern-3
description: ternary 3:2:1, 1/3 each, 25 deg, well mixed
species:
  - {name: L, d: 3.0, fraction: 0.3333333333333333}
  - {name: M, d: 2.0, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: mixed
depth: 50
t_end: 5000
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
# 352 cells instead of the default 224: the 50 d_s layer's y_com error against a 1152-cell
# fourth-order rtol-1e-7 run is 3.9e-4 d_s (288: 5.8e-4, 320: 4.8e-4; face_order 4 at 224: 4.7e-4
# for more CPU), for 0.85 of the CPU of the code and defaults of #16's filing (`python3
# benchmarks/continuum_grid.py config/scenes/tern-3.yaml default 288:2:1e-4 --ref-cells 1152
# --ref-face-order 4`, `python3 benchmarks/continuum_speed.py --against d768c00 --scene tern-3`);
# docs/accuracy.md
model: {numerics: {cells: 352}}
# No small variant: the well-mixed 3:2:1 layer does not flow at 25 deg in a small box. Measured
# on a 12 x 12 base: 15, 22 and 30 d_s deep, with and without the start-up shear, v_avg fell to
# 0.01-0.1 sqrt(g d_s) within 20 time units (the paper's layer is 50 d_s deep). The same mixture
# started large-near-base flows at 30 d_s (tern-3-lnb), which carries the small 3:2:1 comparison.
dem:
  base: [100, 100]
  seeds: [1]
  mpi_ranks: 64
  small: {skip: "the well-mixed 3:2:1 layer arrests at 25 deg in small boxes (15-30 d_s deep); see tern-3-lnb"}
# beyond the paper: the DEM also against the model with the composition-dependent phi_max
compare: {phi_composition: true}
