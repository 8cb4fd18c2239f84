# Paper fig. 6: y_com(t) of ternary 2:1.5:1 at six compositions (f_L, f_M, f_S). The medium
# species rises for a and d, stays nearly flat for b and e, sinks for c and f (sign of alpha_M).
name: tern-2-comp
figure: tern-2-comp
description: ternary 2:1.5:1 at six compositions, 25 deg, well mixed
species:
  - {name: L, d: 2.0, fraction: 0.25}
  - {name: M, d: 1.5, fraction: 0.25}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 25
init: mixed
depth: 28
t_end: 5000
dem: {base: [20, 20], seeds: [1], mpi_ranks: 4, small: {t_end: 300}}
cases:
  # a: the medium species rises clearly; 3 small seeds for the verdicts' DEM uncertainty
  a: {species: [{name: L, d: 2.0, fraction: 0.25}, {name: M, d: 1.5, fraction: 0.25}, {name: S, d: 1.0, fraction: 0.50}],
     dem: {small: {seeds: [1, 2, 3]}}}
  b: {species: [{name: L, d: 2.0, fraction: 0.25}, {name: M, d: 1.5, fraction: 0.50}, {name: S, d: 1.0, fraction: 0.25}]}
  c: {species: [{name: L, d: 2.0, fraction: 0.50}, {name: M, d: 1.5, fraction: 0.25}, {name: S, d: 1.0, fraction: 0.25}]}
  d: {species: [{name: L, d: 2.0, fraction: 0.20}, {name: M, d: 1.5, fraction: 0.10}, {name: S, d: 1.0, fraction: 0.70}]}
  e: {species: [{name: L, d: 2.0, fraction: 0.20}, {name: M, d: 1.5, fraction: 0.70}, {name: S, d: 1.0, fraction: 0.10}]}
  f: {species: [{name: L, d: 2.0, fraction: 0.70}, {name: M, d: 1.5, fraction: 0.20}, {name: S, d: 1.0, fraction: 0.10}]}
