# Paper SM fig. LM_LS: solving the LS pair (M = 1 - L - S) or the LM pair (S = 1 - L - M) gives
# identical y_com.
name: pair-choice
figure: pair-choice
description: ternary solved for the LS or the LM pair, 1.5:1.25:1 and 2:1.5:1, 25 deg
species:
  - {name: L, d: 1.5, fraction: 0.3333333333333333}
  - {name: M, d: 1.25, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: mixed
depth: 28
t_end: 5000
cases:
  r1.5-LS: {model: {evolve: [L, S]}}
  r1.5-LM: {model: {evolve: [L, M]}}
  r2-LS: {species: [{name: L, d: 2.0, fraction: 0.3333333333333333}, {name: M, d: 1.5, fraction: 0.3333333333333333}, {name: S, d: 1.0, fraction: 0.3333333333333334}], model: {evolve: [L, S]}}
  r2-LM: {species: [{name: L, d: 2.0, fraction: 0.3333333333333333}, {name: M, d: 1.5, fraction: 0.3333333333333333}, {name: S, d: 1.0, fraction: 0.3333333333333334}], model: {evolve: [L, M]}}
# drawn together: the LM pair solved as lines, the LS pair as symbols
overlays:
  - {name: r1.5, cases: [r1.5-LM, r1.5-LS], legend: [LM, LS]}
  - {name: r2, cases: [r2-LM, r2-LS], legend: [LM, LS]}
