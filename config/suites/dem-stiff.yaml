# Stiff and extreme DEM cases (the accuracy issue), run by the accuracy target (not by the
# tests: those only check the generated decks' time step and damping without LAMMPS). Tiny
# boxes, short runs: they show that the deck adapts (time step, per-pair damping) and that the
# runs finish, conserve their spheres and flow; the report lists outcome, steps, wall time and
# the bounds of every f_i next to the reference case with the paper's contacts.
name: dem-stiff
figure: stiff-dem
description: stiff and extreme DEM contacts on a tiny binary chute
species:
  - {name: L, d: 1.5, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 25
init: mixed
depth: 6
t_end: 20
output: {profile_times: [0, 10, 20], timeseries_dt: 1}
model: {numerics: {cells: 24}}
dem:
  base: [8, 8]
  small: {base: [8, 8], depth: 6, t_end: 20}
  sampling: {dump_interval: 1, restart_interval: 10, thermo_interval: 1, bin_width: 0.5, average_window: 2}
  # the drag-limited pour and free settling of this layer take about 22 (measured on a 6 x 6
  # base at k_n = 2e5); 60 leaves room for the nearly elastic and the stiff cases
  settle: {max_time: 60}
cases:
  reference:
    description: the paper's contacts (k_n = 2e5, e = 0.88)
  kn2e6:
    description: ten times stiffer contacts, k_n = 2e6 m g/d (the time step shrinks by sqrt(10))
    dem: {contact: {kn: 2.0e+6}}
  e0.5:
    description: strongly dissipative contacts, restitution 0.5
    dem: {contact: {restitution: 0.5}}
  e0.99:
    description: nearly elastic contacts, restitution 0.99
    dem: {contact: {restitution: 0.99}}
