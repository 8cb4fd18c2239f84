# Calibration check (not fitted): the 3:2:1 ternary, a third each by volume, in the plane-shear
# cell at several I, against the monodisperse mu(I) and phi(I) (rule shear_mixtures). A
# Lees-Edwards cell as the monodisperse ones, 12 x 12 x 12 d_s (4 largest diameters): 753
# spheres; the barostat compresses the loose random slab for 6 time units before the shear.
name: shear-ternary
kind: shear
figure: calibration
description: 3:2:1 ternary (1/3 each) in plane shear, compared with the monodisperse rheology
species:
  - {name: L, d: 3.0, fraction: 0.3333333333333333}
  - {name: M, d: 2.0, fraction: 0.3333333333333333}
  - {name: S, d: 1.0, fraction: 0.3333333333333334}
shear: {boundaries: lees-edwards, walls: null, pressure: 10, gap: 12, box: [12, 12], inertial_number: 0.1,
        strain: 3, t_min: 12, t_compress: 6}
model: {parameter_set: default}
dem:
  seeds: [1]
  sampling: {stress: false, restart_interval: 1000.0, thermo_interval: 0.1}
cases:
  I0.05: {shear: {inertial_number: 0.05}}
  I0.1: {shear: {inertial_number: 0.1}}
  I0.3: {shear: {inertial_number: 0.3}}
