# A DEM scene small enough for CI: a few hundred spheres for a few time units.
name: tiny-dem
figure: tiny-dem
species:
  - {name: L, d: 1.5, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 27
init: mixed
depth: 5
t_end: 4
output: {profile_times: [0, 2, 4], timeseries_dt: 0.5}
model: {numerics: {cells: 24}}
dem:
  base: [6, 6]
  seeds: [1]
  small: {base: [6, 6], depth: 5, t_end: 4, seeds: [1, 2]}   # two seeds: a seed spread for the verdicts
  sampling: {dump_interval: 0.5, restart_interval: 2, thermo_interval: 0.5, bin_width: 0.5, average_window: 1.0}
  settle: {max_time: 40}
