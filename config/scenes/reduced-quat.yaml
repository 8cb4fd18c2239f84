# Paper SM fig. Quat_ternary: a quaternary with two species of equal size equals the ternary
# (docs/model.md open point 2: equal sizes are one material). Generated layout: *-tern vs *-quat.
name: reduced-quat
figure: reduced-quat
description: quaternary with two equal sizes (medium split in halves) vs the ternary, 25 deg
species: &id001
- {name: L, d: 1.5, fraction: 0.3333333333333333}
- {name: M, d: 1.25, fraction: 0.3333333333333333}
- {name: S, d: 1.0, fraction: 0.3333333333333333}
theta: 25
init: mixed
depth: 28
t_end: 5000
cases:
  r1.5-eq-tern:
    species: *id001
  r1.5-eq-quat:
    species:
    - {name: L, d: 1.5, fraction: 0.3333333333333333}
    - {name: Ma, d: 1.25, fraction: 0.16666666666666666}
    - {name: Mb, d: 1.25, fraction: 0.16666666666666666}
    - {name: S, d: 1.0, fraction: 0.3333333333333333}
  r1.5-c1-tern:
    species:
    - {name: L, d: 1.5, fraction: 0.1}
    - {name: M, d: 1.25, fraction: 0.2}
    - {name: S, d: 1.0, fraction: 0.7}
  r1.5-c1-quat:
    species:
    - {name: L, d: 1.5, fraction: 0.1}
    - {name: Ma, d: 1.25, fraction: 0.1}
    - {name: Mb, d: 1.25, fraction: 0.1}
    - {name: S, d: 1.0, fraction: 0.7}
  r1.5-c2-tern:
    species:
    - {name: L, d: 1.5, fraction: 0.25}
    - {name: M, d: 1.25, fraction: 0.25}
    - {name: S, d: 1.0, fraction: 0.5}
  r1.5-c2-quat:
    species:
    - {name: L, d: 1.5, fraction: 0.25}
    - {name: Ma, d: 1.25, fraction: 0.125}
    - {name: Mb, d: 1.25, fraction: 0.125}
    - {name: S, d: 1.0, fraction: 0.5}
  r2-eq-tern:
    species:
    - {name: L, d: 2.0, fraction: 0.3333333333333333}
    - {name: M, d: 1.5, fraction: 0.3333333333333333}
    - {name: S, d: 1.0, fraction: 0.3333333333333333}
  r2-eq-quat:
    species:
    - {name: L, d: 2.0, fraction: 0.3333333333333333}
    - {name: Ma, d: 1.5, fraction: 0.16666666666666666}
    - {name: Mb, d: 1.5, fraction: 0.16666666666666666}
    - {name: S, d: 1.0, fraction: 0.3333333333333333}
  r2-c1-tern:
    species:
    - {name: L, d: 2.0, fraction: 0.1}
    - {name: M, d: 1.5, fraction: 0.2}
    - {name: S, d: 1.0, fraction: 0.7}
  r2-c1-quat:
    species:
    - {name: L, d: 2.0, fraction: 0.1}
    - {name: Ma, d: 1.5, fraction: 0.1}
    - {name: Mb, d: 1.5, fraction: 0.1}
    - {name: S, d: 1.0, fraction: 0.7}
  r2-c2-tern:
    species:
    - {name: L, d: 2.0, fraction: 0.25}
    - {name: M, d: 1.5, fraction: 0.25}
    - {name: S, d: 1.0, fraction: 0.5}
  r2-c2-quat:
    species:
    - {name: L, d: 2.0, fraction: 0.25}
    - {name: Ma, d: 1.5, fraction: 0.125}
    - {name: Mb, d: 1.5, fraction: 0.125}
    - {name: S, d: 1.0, fraction: 0.5}
# drawn together: the quaternary as lines, the ternary as symbols (size classes matched by diameter)
overlays:
  - {name: r1.5-c1, cases: [r1.5-c1-quat, r1.5-c1-tern], legend: [quat, tern]}
  - {name: r1.5-c2, cases: [r1.5-c2-quat, r1.5-c2-tern], legend: [quat, tern]}
  - {name: r1.5-eq, cases: [r1.5-eq-quat, r1.5-eq-tern], legend: [quat, tern]}
  - {name: r2-c1, cases: [r2-c1-quat, r2-c1-tern], legend: [quat, tern]}
  - {name: r2-c2, cases: [r2-c2-quat, r2-c2-tern], legend: [quat, tern]}
  - {name: r2-eq, cases: [r2-eq-quat, r2-eq-tern], legend: [quat, tern]}
