# Paper SM: lift on vs off changes little. The paper gives no values for A and B; these are
# ILLUSTRATIVE (lift factor 1 + (A - B r) tan(theta) of 1.05-1.10 at 25 deg, the "< 10 %" the
# paper quotes), not from the paper.
name: lift
figure: lift
description: lift on vs off, 1.5:1.25:1 and 2:1.5:1, 25 deg
species:
  - {name: L, d: 1.5, fraction: 0.3333333333333333}
  - {name: M, d: 1.25, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: mixed
depth: 28
t_end: 5000
cases:
  r1.5-off: {}
  r1.5-on: {model: {lift: {enabled: true, A: 0.4, B: 0.15}}}
  r2-off: {species: [{name: L, d: 2.0, fraction: 0.3333333333333333}, {name: M, d: 1.5, fraction: 0.3333333333333333}, {name: S, d: 1.0, fraction: 0.3333333333333334}]}
  r2-on: {species: [{name: L, d: 2.0, fraction: 0.3333333333333333}, {name: M, d: 1.5, fraction: 0.3333333333333333}, {name: S, d: 1.0, fraction: 0.3333333333333334}], model: {lift: {enabled: true, A: 0.4, B: 0.15}}}
# drawn together: lift off as lines, on as symbols
overlays:
  - {name: r1.5, cases: [r1.5-off, r1.5-on], legend: ["off", "on"]}
  - {name: r2, cases: [r2-off, r2-on], legend: ["off", "on"]}
