# Paper SM fig. S1: binary 2:1 at five compositions; solving the transport equation for L or
# for S (the other is 1 - f) gives identical y_com(t).
name: binary-r2
figure: binary-r2
description: binary 2:1, 25 deg, well mixed, solved for L and for S
species:
  - {name: L, d: 2.0, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 25
init: mixed
depth: 28
t_end: 5000
cases:
  fL0.05-solveL: {species: [{name: L, d: 2.0, fraction: 0.05}, {name: S, d: 1.0, fraction: 0.95}], model: {evolve: [L]}}
  fL0.05-solveS: {species: [{name: L, d: 2.0, fraction: 0.05}, {name: S, d: 1.0, fraction: 0.95}], model: {evolve: [S]}}
  fL0.25-solveL: {species: [{name: L, d: 2.0, fraction: 0.25}, {name: S, d: 1.0, fraction: 0.75}], model: {evolve: [L]}}
  fL0.25-solveS: {species: [{name: L, d: 2.0, fraction: 0.25}, {name: S, d: 1.0, fraction: 0.75}], model: {evolve: [S]}}
  fL0.50-solveL: {model: {evolve: [L]}}
  fL0.50-solveS: {model: {evolve: [S]}}
  fL0.75-solveL: {species: [{name: L, d: 2.0, fraction: 0.75}, {name: S, d: 1.0, fraction: 0.25}], model: {evolve: [L]}}
  fL0.75-solveS: {species: [{name: L, d: 2.0, fraction: 0.75}, {name: S, d: 1.0, fraction: 0.25}], model: {evolve: [S]}}
  fL0.95-solveL: {species: [{name: L, d: 2.0, fraction: 0.95}, {name: S, d: 1.0, fraction: 0.05}], model: {evolve: [L]}}
  fL0.95-solveS: {species: [{name: L, d: 2.0, fraction: 0.95}, {name: S, d: 1.0, fraction: 0.05}], model: {evolve: [S]}}
# drawn together (results/figures/binary-r2/overlays.png): L solved as lines, S as symbols
overlays:
  - {name: fL0.05, cases: [fL0.05-solveL, fL0.05-solveS], legend: [solveL, solveS]}
  - {name: fL0.25, cases: [fL0.25-solveL, fL0.25-solveS], legend: [solveL, solveS]}
  - {name: fL0.50, cases: [fL0.50-solveL, fL0.50-solveS], legend: [solveL, solveS]}
  - {name: fL0.75, cases: [fL0.75-solveL, fL0.75-solveS], legend: [solveL, solveS]}
  - {name: fL0.95, cases: [fL0.95-solveL, fL0.95-solveS], legend: [solveL, solveS]}
