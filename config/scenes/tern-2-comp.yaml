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
# 288 cells instead of the default 224: the cases' y_com errors against a 1152-cell fourth-order
# rtol-1e-7 run are at most 3.9e-4 d_s (e; d 3.0e-4, f 3.7e-4; at 256 cells 2.6e-4 to 5.0e-4; at
# 224 3.5e-4 to 6.5e-4, b, d and e above the 5e-4 aim), for 0.74 of the CPU of the code and defaults of #16's filing (`python3
# benchmarks/continuum_grid.py config/scenes/tern-2-comp.yaml --case tern-2-comp-e default 224:2:1e-4
# --ref-cells 1152 --ref-face-order 4`, `python3 benchmarks/continuum_speed.py --against d768c00
# --scene tern-2-comp`; docs/accuracy.md)
model: {numerics: {cells: 288}}
cases:
  # a: the medium species rises clearly; 3 small seeds for the verdicts' DEM uncertainty
  a: {species: [{name: L, d: 2.0, fraction: 0.25}, {name: M, d: 1.5, fraction: 0.25}, {name: S, d: 1.0, fraction: 0.50}],
     dem: {small: {seeds: [1, 2, 3]}}}
  b: {species: [{name: L, d: 2.0, fraction: 0.25}, {name: M, d: 1.5, fraction: 0.50}, {name: S, d: 1.0, fraction: 0.25}]}
  c: {species: [{name: L, d: 2.0, fraction: 0.50}, {name: M, d: 1.5, fraction: 0.25}, {name: S, d: 1.0, fraction: 0.25}]}
  d: {species: [{name: L, d: 2.0, fraction: 0.20}, {name: M, d: 1.5, fraction: 0.10}, {name: S, d: 1.0, fraction: 0.70}]}
  e: {species: [{name: L, d: 2.0, fraction: 0.20}, {name: M, d: 1.5, fraction: 0.70}, {name: S, d: 1.0, fraction: 0.10}]}
  f: {species: [{name: L, d: 2.0, fraction: 0.70}, {name: M, d: 1.5, fraction: 0.20}, {name: S, d: 1.0, fraction: 0.10}]}
