# Stiff and extreme model cases (the accuracy issue). Each case must end with the expected
# result or a clear, early message: tests/test_continuum_stiff.py asserts it (short t_end,
# coarse grids), the accuracy target runs them at the scene's own grid and t_end and lists
# outcome, steps, wall time, conservation error and the bounds of every f_i in the report.
# The rheology is pinned here (the placeholder values of scene/parameters/default.yaml), so
# that the steady-flow window mu_s < tan(theta) < mu_m (a = 0) is 18.881..29.118 degrees
# whatever set a run calibrates: the window cases sit 0.2 degrees inside and outside its ends.
name: stiff
figure: stiff-model
description: stiff and extreme model cases
species:
  - {name: L, d: 2.0, fraction: 0.3333333333333333}
  - {name: M, d: 1.5, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
theta: 25
init: mixed
depth: 28
t_end: 2000
model: {mu_s: 0.342, mu_m: 0.557, I0: 0.069, phi_max: 0.6, beta: 0.2, a: 0.0, c: 3.0}
cases:
  ratio5:
    description: binary 5:1, half each (alpha0 at r = 5 is slightly negative with the Yennemadi fit)
    species: [{name: L, d: 5.0, fraction: 0.5}, {name: S, d: 1.0, fraction: 0.5}]
  ten-species:
    description: ten species, diameters 1 to 3 evenly spaced, 0.1 each
    species:
      - {name: s01, d: 3.0, fraction: 0.1}
      - {name: s02, d: 2.7777777777777777, fraction: 0.1}
      - {name: s03, d: 2.5555555555555554, fraction: 0.1}
      - {name: s04, d: 2.3333333333333335, fraction: 0.1}
      - {name: s05, d: 2.111111111111111, fraction: 0.1}
      - {name: s06, d: 1.8888888888888888, fraction: 0.1}
      - {name: s07, d: 1.6666666666666667, fraction: 0.1}
      - {name: s08, d: 1.4444444444444444, fraction: 0.1}
      - {name: s09, d: 1.2222222222222223, fraction: 0.1}
      - {name: s10, d: 1.0, fraction: 0.1}
  trace:
    description: binary 2:1 with a trace of large particles (f_L = 0.001)
    species: [{name: L, d: 2.0, fraction: 0.001}, {name: S, d: 1.0, fraction: 0.999}]
  near-pure:
    description: binary 2:1, nearly pure large (f_L = 0.999, a trace of small)
    species: [{name: L, d: 2.0, fraction: 0.999}, {name: S, d: 1.0, fraction: 0.001}]
  window-low-inside:
    description: 0.2 degrees above the lower end of the steady-flow window (slow flow)
    theta: 19.08
  window-high-inside:
    description: 0.2 degrees below the upper end of the steady-flow window (fast flow)
    theta: 28.92
  window-low-outside:
    description: 0.2 degrees below the window; must be refused before integrating
    theta: 18.68
  window-high-outside:
    description: 0.2 degrees above the window; must be refused before integrating
    theta: 29.32
  no-diffusion:
    description: diffusion switched off (b = 1e-9; b = 0 is refused by the scene check), sharp fronts
    model: {b: 1.0e-9}
  thin:
    description: a very thin layer, 5 d_s at rest
    depth: 5
  thick:
    description: a thick layer, 200 d_s at rest
    depth: 200
  lnb:
    description: sharp large-near-base start (layers L, then M, then S from the base up)
    init: lnb
