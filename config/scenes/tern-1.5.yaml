# Paper fig. 3 (profiles at several t) and fig. 4a (y_com(t)): ternary 1.5:1.25:1, equal parts.
name: tern-1.5
figure: tern-1.5
description: ternary 1.5:1.25:1, 1/3 each, 25 deg, well mixed
species:
  - {name: L, d: 1.5, fraction: 0.3333333333333333}
  - {name: M, d: 1.25, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: mixed
depth: 28
t_end: 5000
output: {profile_times: [0, 100, 500, 1000, 2000, 5000]}
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4, small: {seeds: [1, 2, 3, 4], t_end: 1300}}
# 4 small seeds: the fewest that detect the drag x 1.3 on y_com_L at 80 % power with the seed sd
# measured on the present base (docs/verdicts.md, "Seeds sized by power"); to t = 1300: the steady state of the 15 d_s layer
# (the model reaches 90 % of its steady y_com_L - y_com_S separation at t = 1250 with the
# committed set, 84 % at t = 1000: `python -m continuum config/scenes/tern-1.5.yaml --variant
# small --set t_end=3000 -o DIR`), so one verdict speaks of the steady profiles
