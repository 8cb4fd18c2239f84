# Paper fig. 4a,b: the tern-1.5 mixture at 30 deg (v_avg more than 4x that at 25 deg).
# With the uncalibrated placeholder set tan(30) > mu_m: no steady state exists, so the model
# may run an accelerating flow to t_end (model.allow_accelerating). With the calibrated set
# (mu_m = 0.79, weakly determined: the calibration DEM reaches I <= 0.3) 30 deg lies inside the
# steady window, an extrapolation of mu(I) beyond the fitted range.
name: tern-1.5-30
figure: tern-1.5-30
description: ternary 1.5:1.25:1, 1/3 each, 30 deg, well mixed
species:
  - {name: L, d: 1.5, fraction: 0.3333333333333333}
  - {name: M, d: 1.25, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 30
init: mixed
depth: 28
t_end: 5000
# 352 cells and 8 Newton iterations per step (scipy's 4 cut the fast flow's long steps: 3528 RHS
# instead of 1303): y_com within 1.3e-3 d_s of a 576-cell rtol 1e-7 run (2.0e-3 of a 1152-cell one) in 0.52 s, where the
# default 224 cells leave 3.0e-3 in 0.37 s and the code of #16's filing at its defaults 2.4e-3 in
# 0.58 s (`python3 benchmarks/continuum_grid.py config/scenes/tern-1.5-30.yaml 224 352:2:1e-4:8`)
model: {allow_accelerating: true, numerics: {cells: 352, newton_iterations: 8}}
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4}
