# Paper figs. 11-12: ternary 3:2:1 (large size ratio), 100 x 100 base, ~50 d deep.
name: tern-3
figure: tern-3
description: ternary 3:2:1, 1/3 each, 25 deg, well mixed
species:
  - {name: L, d: 3.0, fraction: 0.3333333333333333}
  - {name: M, d: 2.0, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: mixed
depth: 50
t_end: 5000
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
dem: {base: [100, 100], seeds: [1], mpi_ranks: 64, small: {base: [12, 12], depth: 15}}
