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
# 288 cells at surface refinement 4, fourth-order face exchanges and the exact dilatancy Jacobian
# (the depth and the pressure's coupling to phi in BDF's Newton matrix, continuum.newton): the
# whole layer crosses phi's floor near t = 2050, where the frozen-h-and-P Jacobian's iterations
# fail (7025 RHS evaluations against 1441, 5100 of them in t = 2000-2250). Steps of at most 50 time units: BDF's error estimate (an RMS over the layer) let single
# steps of 60-400 units run across that crossing and the later slow segregation, 2.7e-4 d_s of
# time error in y_com; capped, the error is the surface cells' (docs/accuracy.md, "What decides the
# error", against 1152 cells)
model:
  allow_accelerating: true
  numerics: {cells: 288, surface_refinement: 4, face_order: 4, dilatancy_jacobian: exact, max_step: 50}
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4}
