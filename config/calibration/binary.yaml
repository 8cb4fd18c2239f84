# Calibration (not a paper figure): a binary 2:1 mixture, well mixed, whose y_com(t) fixes the
# drag coefficient c (the model with the fitted rheology is matched to it), and whose bulk
# phi at varying local composition fits the composition-dependent phi_max option.
name: calib-binary
figure: calibration
description: binary 2:1, 50/50, 26 deg, well mixed, for the drag coefficient c
species:
  - {name: L, d: 2.0, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 26
init: mixed
depth: 12
t_end: 200
output: {timeseries_dt: 2}
# the placeholder set fixes only the amount of material placed (depth x phi_max), so the
# calibration never depends on an earlier fit; the fits override every fitted value
model: {parameter_set: default}
dem:
  base: [10, 10]
  seeds: [1]
  small: {base: [10, 10], depth: 12, t_end: 200, seeds: [1]}
  sampling: {stress: true, dump_interval: 2.0, restart_interval: 50.0, average_window: 20.0}
