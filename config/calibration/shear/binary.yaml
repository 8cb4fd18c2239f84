# Calibration check (not fitted): the 2:1 binary, half each by volume, in the plane-shear cell
# at several I, against the monodisperse mu(I) and phi(I) with I on the local volume-weighted
# mean diameter (rule shear_mixtures). A Lees-Edwards cell as the monodisperse ones (homogeneous:
# no segregation, no walls), 8 x 8 x 8 d_s (4 largest diameters): 296 S + 37 L spheres, placed at
# random in a loose slab; the barostat compresses them for 6 time units before the shear.
name: shear-binary
kind: shear
figure: calibration
description: 2:1 binary (50/50) in plane shear, compared with the monodisperse rheology
species:
  - {name: L, d: 2.0, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
shear: {boundaries: lees-edwards, walls: null, pressure: 10, gap: 8, box: [8, 8], inertial_number: 0.1,
        strain: 3, t_min: 12, t_compress: 6}
model: {parameter_set: default}
dem:
  seeds: [1]
  sampling: {stress: false, restart_interval: 1000.0, thermo_interval: 0.1}
cases:
  I0.03: {shear: {inertial_number: 0.03}}
  I0.1: {shear: {inertial_number: 0.1}}
  I0.3: {shear: {inertial_number: 0.3}}
