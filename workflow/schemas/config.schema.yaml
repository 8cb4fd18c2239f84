$schema: "https://json-schema.org/draft/2020-12/schema"
description: workflow configuration (config/config.yaml); scenes have their own schema in scene/scene.schema.yaml
type: object
additionalProperties: false
properties:
  scenes_dir:
    type: string
    default: config/scenes
  scenes:
    type: array
    items: {type: string}
    default: []
    description: scene file stems to run; empty means every file in scenes_dir
  variant:
    type: string
    enum: [small, paper]
    default: small
  dem:
    type: boolean
    default: true
  lmp:
    type: string
    default: lmp
    description: LAMMPS binary
  mpirun:
    type: string
    default: "mpirun --allow-run-as-root --oversubscribe"
    description: MPI launcher prefix used when a DEM run has more than one rank
  overlay_figures:
    type: array
    items: {type: string}
    default: [binary-r2, lift, pair-choice, reduced-quat]
    description: >
      model-only paper figures that overlay two cases (case names differing in their last
      '-' token, e.g. ...-solveL and ...-solveS): lines for the first, symbols for the second
  calibration:
    type: object
    default: {}
    additionalProperties: false
    description: >
      calibration of mu_s, mu_m, I0, phi_max, beta, a, c (and chi_phi) from this run's own DEM
      (workflow/rules/calibration.smk); the DEM comparisons of the default run use the refitted set
    properties:
      enabled: {type: boolean, default: true, description: "false: the DEM comparisons use the committed set"}
      scenes_dir: {type: string, default: config/calibration}
      min_steady_angles: {type: integer, minimum: 4, default: 4, description: "fewer steady monodisperse angles: no set is written"}
      steady_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.4, description: "last fraction of each run: steady test and averages"}
      steady_tolerance: {type: number, default: 0.03, description: "largest relative change of v_avg between the halves of that window"}
      v_arrest: {type: number, default: 0.05, description: "a run whose v_avg falls below this (sqrt(g d_s)) has stopped"}
      bin_width: {type: number, default: 1.0, description: "stress bin width, d_s"}
      drag_bounds: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [0.5, 30.0], description: "search interval of c"}
  phi_composition_figures:
    type: array
    items: {type: string}
    default: [tern-3]
    description: "DEM scenes (figure ids) whose comparison also runs the model with the composition-dependent phi_max"
required: [scenes_dir, variant]
