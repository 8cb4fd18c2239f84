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
# 288 uniform cells (the default 224 are refined towards the surface; here the interface crosses
# the whole depth) with fourth-order face exchanges (face_order 4): the sharp large-near-base start
# keeps the y_com error limited by the species transport at the interface, which SG's second
# order leaves at 2.7e-3 d_s, fourth order at 3.0e-4 (against a 1152-cell fourth-order rtol-1e-7 run),
# and rtol 5e-4 costs no accuracy (the space error dominates; at 1e-3 the late long steps' time
# error reached 4e-4 at 336 cells on tern-2-lnb): CPU 0.81 of the code and
# defaults of #16's filing (`python3 benchmarks/continuum_grid.py config/scenes/tern-3-lnb.yaml default
# 288:1:1e-4:4:2 --ref-cells 1152`, `python3 benchmarks/continuum_speed.py --against d768c00
# --scene tern-3-lnb`; docs/accuracy.md). 288 is a multiple of 3: the layers' interfaces
# start on faces (304-352 cells, which cut a cell, leave 5-7e-4 on tern-3-lnb)
model: {numerics: {cells: 288, surface_refinement: 1, face_order: 4, rtol: 5.0e-4, atol: 5.0e-7}}
output: {profile_times: [0, 200, 400, 500, 600, 800, 1000]}
# small variant: 12 x 12 base (4 large diameters), 30 d_s deep (at 15-22 d_s the settled 3:2:1
# layer does not flow at 25 deg), to t = 600. The small variant's model is also restarted from the
# DEM's state (#33, as the paper does for tern-2-lnb; the paper's run of this scene ends at
# t = 1000, just after its spanwise bands have gone at t = 800, so it has no restart). The small
# box is too narrow for bands, and its species' y_com come closest only near t = 550 (three seeds,
# 2026-12-24), too late to leave a window after it, so it restarts at t = 300, well after its
# start-up (v_avg steady from t = 100), and is judged over the 300 after, while the layers
# interdiffuse. One seed here (the one_seed target's figure); config/verify.yaml runs three for
# its verdicts
dem: {base: [100, 100], seeds: [1], mpi_ranks: 64,
      small: {base: [12, 12], depth: 30, t_end: 600, restart_model_at: 300}}
# beyond the paper: the DEM also against the model with the composition-dependent phi_max
compare: {phi_composition: true}
