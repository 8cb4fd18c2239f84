# A model-only scene for the end-to-end test.
name: tiny-model
figure: tiny-model
species:
  - {name: L, d: 2.0, fraction: 0.3}
  - {name: M, d: 1.5, fraction: 0.3}
  - {name: S, d: 1.0, fraction: 0.4}
theta: 25
depth: 12
t_end: 200
model: {numerics: {cells: 24}}
