# Calibration (not a paper figure): monodisperse plane shear at imposed normal stress,
# sweeping the inertial number past the chutes' range (I <= 0.3) on both sides, so that
# mu(I) and phi(I) are pinned where the chutes cannot reach (workflow/rules/shear.smk).
# Lees-Edwards cells (periodic in x, y, z; the box tilts; a barostat holds sigma_yy = P on
# the box height): homogeneous shear, one point a cell from the global stress. Between walls
# (boundaries: walls) an 8 d gap localised the flow (the velocity gradient at one wall or the
# other, seed by seed) and its per-cell points scattered by up to 0.1 in mu between two seeds.
# 6 x 6 x 6 d at phi_max: 248 spheres; P = 10 rho_p g d_s (k_n / (P d) ~ 1e4, as in the
# chutes' bulk). Steady as the chutes, judged on mu and phi (analysis.calibration.shear). The cost is the
# number of steps, strain / (gammadot dt): the lowest I dominates, so the strain falls with I
# (the steady window is the last 30 % of it).
name: shear-mono
kind: shear
figure: calibration
description: monodisperse Lees-Edwards shear at imposed normal stress for the rheology calibration
species:
  - {name: S, d: 1.0, fraction: 1.0}
shear: {boundaries: lees-edwards, walls: null, pressure: 10, gap: 6, box: [6, 6], inertial_number: 0.1,
        strain: 5, t_min: 12, t_compress: 3}
# the placeholder set fixes only the amount of material placed (gap x phi_max), as in the chutes
model: {parameter_set: default}
dem:
  seeds: [1]
  sampling: {stress: false, restart_interval: 1000.0, thermo_interval: 0.1}
cases:
  I0.002: {shear: {inertial_number: 0.002, strain: 1.0}}
  I0.005: {shear: {inertial_number: 0.005, strain: 1.5}}
  I0.01: {shear: {inertial_number: 0.01, strain: 2.0}}
  I0.02: {shear: {inertial_number: 0.02, strain: 3.0}, dem: {seeds: [1, 2]}}
  I0.035: {shear: {inertial_number: 0.035, strain: 4.0}, dem: {seeds: [1, 2]}}
  I0.05: {shear: {inertial_number: 0.05, strain: 4.0}, dem: {seeds: [1, 2]}}
  I0.07: {shear: {inertial_number: 0.07, strain: 4.0}, dem: {seeds: [1, 2]}}
  # three seeds where mu(I) bends (I0 is decided there): each run costs about 20 s
  I0.1: {shear: {inertial_number: 0.1}, dem: {seeds: [1, 2, 3]}}
  I0.15: {shear: {inertial_number: 0.15}, dem: {seeds: [1, 2, 3]}}
  I0.2: {shear: {inertial_number: 0.2}, dem: {seeds: [1, 2, 3]}}
  I0.25: {shear: {inertial_number: 0.25}, dem: {seeds: [1, 2, 3]}}
  I0.3: {shear: {inertial_number: 0.3}, dem: {seeds: [1, 2, 3]}}
  I0.37: {shear: {inertial_number: 0.37}, dem: {seeds: [1, 2, 3]}}
  I0.45: {shear: {inertial_number: 0.45}, dem: {seeds: [1, 2, 3]}}
  I0.52: {shear: {inertial_number: 0.52}, dem: {seeds: [1, 2, 3]}}
  I0.6: {shear: {inertial_number: 0.6}, dem: {seeds: [1, 2, 3]}}
  I0.7: {shear: {inertial_number: 0.7}, dem: {seeds: [1, 2, 3]}}
  I0.8: {shear: {inertial_number: 0.8}, dem: {seeds: [1, 2, 3]}}
  I0.9: {shear: {inertial_number: 0.9}, dem: {seeds: [1, 2, 3]}}
  I1.0: {shear: {inertial_number: 1.0}, dem: {seeds: [1, 2, 3]}}
  I1.15: {shear: {inertial_number: 1.15}, dem: {seeds: [1, 2, 3]}}
  I1.3: {shear: {inertial_number: 1.3}, dem: {seeds: [1, 2]}}
