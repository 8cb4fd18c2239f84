# Calibration (not a paper figure): monodisperse periodic chutes across the steady-flow range.
# Their steady states give mu = |tau|/P, I and phi in the bulk (per-atom DEM stress, contact
# plus kinetic parts) for the fits of mu(I), phi(I) and a (workflow/rules/calibration.smk).
# Small boxes by default (10 x 10 base, 12 d deep, t = 150: about 10-15 min each on one core of a shared machine).
name: calib-mono
figure: calibration
description: monodisperse chute for the rheology calibration
species:
  - {name: S, d: 1.0, fraction: 1.0}
theta: 23
init: mixed
depth: 12
t_end: 150
output: {timeseries_dt: 2}
dem:
  base: [10, 10]
  seeds: [1]
  small: {base: [10, 10], depth: 12, t_end: 150, seeds: [1]}
  sampling: {stress: true, dump_interval: 2.0, restart_interval: 50.0, average_window: 20.0}
cases:
  th21: {theta: 21}
  th22: {theta: 22}
  th23: {theta: 23}
  th24: {theta: 24}
  th25: {theta: 25}
  th26: {theta: 26}
