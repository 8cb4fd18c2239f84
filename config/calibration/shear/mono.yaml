# Calibration (not a paper figure): monodisperse plane shear at imposed normal pressure,
# sweeping the inertial number past the chutes' range (I <= 0.3) on both sides, so that
# mu(I) and phi(I) are pinned where the chutes cannot reach (workflow/rules/shear.smk).
# Steadiness as in the chutes, judged on the wall friction and the gap (analysis.shear); the
# sheared stage lasts at least t_min = 30: at high I the lid needs time to settle its gap, and a
# window of 3 time units (t_min = 10) left the per-bin mu scattered by +-0.1 at I ~ 0.5.
# 5 x 5 box, gap 8 d, P = 10 rho_p g d_s (k_n / (P d) ~ 1e4 as in the chutes' bulk): 229 flowing
# spheres and 2 x 20 wall spheres. The cost is the number of steps, strain / (gammadot dt):
# the lowest I dominates (I = 1e-3: strain 1 is 316 time units), so the strain falls with I.
name: shear-mono
kind: shear
figure: calibration
description: monodisperse plane shear at imposed pressure for the rheology calibration
species:
  - {name: S, d: 1.0, fraction: 1.0}
shear: {pressure: 10, gap: 8, box: [5, 5], inertial_number: 0.01, strain: 2, t_min: 30, t_compress: 3}
# the placeholder set fixes only the amount of material placed (gap x phi_max), as in the chutes
model: {parameter_set: default}
dem:
  seeds: [1]
  sampling: {stress: true, restart_interval: 1000.0, thermo_interval: 0.1}
cases:
  I0.001: {shear: {inertial_number: 0.001, strain: 1.0}}
  I0.003: {shear: {inertial_number: 0.003, strain: 1.5}}
  I0.01: {shear: {inertial_number: 0.01}}
  I0.03: {shear: {inertial_number: 0.03}}
  I0.1: {shear: {inertial_number: 0.1}}
  I0.3: {shear: {inertial_number: 0.3}}
  I0.6: {shear: {inertial_number: 0.6}}
  I1.0: {shear: {inertial_number: 1.0}}
  I2.0: {shear: {inertial_number: 2.0}}
