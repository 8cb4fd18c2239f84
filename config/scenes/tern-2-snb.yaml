# Paper fig. 9c,e: ternary 2:1.5:1 started small-near-base; v_avg peaks near t ~ 500.
name: tern-2-snb
figure: tern-2-snb
description: ternary 2:1.5:1, 1/3 each, 25 deg, small near base
species:
  - {name: L, d: 2.0, fraction: 0.3333333333333333}
  - {name: M, d: 1.5, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: snb
depth: 28
t_end: 5000
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4, small: {seeds: [1, 2, 3]}}   # 3 small seeds: the verdicts' DEM uncertainty
