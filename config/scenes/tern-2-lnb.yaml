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
# 288 uniform cells (the default 224 are refined towards the surface; here the interface crosses
# the whole depth) with fourth-order face exchanges (face_order 4): the sharp large-near-base start
# keeps the y_com error limited by the species transport at the interface, which SG's second
# order leaves at 1.3e-3 d_s, fourth order at 1.6e-4 (against a 1152-cell fourth-order rtol-1e-7 run),
# and rtol 5e-4 costs no accuracy (the space error dominates; at 1e-3 the late long steps' time
# error reached 4e-4 at 336 cells on tern-2-lnb): CPU 0.85 of the code and
# defaults of #16's filing (`python3 benchmarks/continuum_grid.py config/scenes/tern-2-lnb.yaml default
# 288:1:1e-4:4:2 --ref-cells 1152`, `python3 benchmarks/continuum_speed.py --against d768c00
# --scene tern-2-lnb`; docs/accuracy.md). 288 is a multiple of 3: the layers' interfaces
# start on faces (304-352 cells, which cut a cell, leave 5-7e-4 on tern-3-lnb)
model: {numerics: {cells: 288, surface_refinement: 1, face_order: 4, rtol: 5.0e-4, atol: 5.0e-7}}
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
# 3 small seeds: the verdicts' DEM uncertainty (the base is the default: two layers of spheres as
# large as the largest species, on which the large spheres do not slide, docs/dem.md). The paper
# restarts at t = 1000, where its layers have interdiffused to nearly one y_com; the small variant
# restarts at its own such point (well_mixed: the species' y_com closest), which its 15 d_s layer
# reaches near t = 500 (spread 3.3 d_s at t = 390 and falling, run of 2026-12-23), hence t_end 700
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4, restart_model_at: 1000,
      small: {restart_model_at: well_mixed, t_end: 700, seeds: [1, 2, 3]}}
