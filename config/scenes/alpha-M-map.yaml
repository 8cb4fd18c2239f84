# Paper fig. 7: alpha_M(f_L, f_S) of the 2:1.5:1 mixture over the whole simplex, with its zero
# contour (model only, no time integration).
name: alpha-M-map
figure: alpha-M-map
kind: alpha_map
description: net upward force on the medium species of a 2:1.5:1 mixture
species:
  - {name: L, d: 2.0, fraction: 0.3333333333333333}
  - {name: M, d: 1.5, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
