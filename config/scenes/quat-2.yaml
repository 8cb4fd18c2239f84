# Paper fig. 8: quaternary 2:1.5:1.25:1, equal parts, 26 deg; the layer grows from ~35 to ~39 d
# by t = 6000.
name: quat-2
figure: quat-2
description: quaternary 2:1.5:1.25:1, 1/4 each, 26 deg, well mixed
species:
  - {name: L, d: 2.0, fraction: 0.25}
  - {name: M1, d: 1.5, fraction: 0.25}
  - {name: M2, d: 1.25, fraction: 0.25}
  - {name: S, d: 1.0, fraction: 0.25}
theta: 26
init: mixed
depth: 35
t_end: 6000
output: {profile_times: [0, 500, 1000, 3000, 6000]}
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4}
