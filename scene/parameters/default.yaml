# The UNCALIBRATED placeholder, kept for reference (model.parameter_set: default); scenes use the
# committed fit scene/parameters/calibrated.yaml unless they name another set.
# UNCALIBRATED: mu_s, mu_m, I0, c are the placeholder rheology of the peer-solver anchors
# (benchmarks/pdepe_peer.py); phi_max, beta are guesses in the range docs/model.md gives
# (bulk phi 0.55-0.60); a = 0. The calibration target replaces this with a fitted set.
name: default
calibrated: false
provenance: >
  placeholder: peer-anchor rheology (mu_s 0.342, mu_m 0.557, I0 0.069, c 3), phi_max 0.6 and
  beta 0.2 guessed, a = 0; b and the Yennemadi constants as given by the paper
values:
  mu_s: 0.342
  mu_m: 0.557
  I0: 0.069
  phi_max: 0.6
  beta: 0.2
  a: 0.0
  c: 3.0
  b: 0.041
  lambda1: 20.3
  lambda2: 2.11
  R1: 0.25
  R2: 4.17
