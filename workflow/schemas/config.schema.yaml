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
  figure_formats:
    type: array
    items: {type: string, enum: [png, pdf, svg]}
    contains: {const: png}
    default: [png]
    description: >
      file formats of every figure; png is the one the report shows, add pdf or svg for
      vector copies next to it (each costs about as much again as the png)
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
      steady_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.3, description: "last fraction of each run: steady test and averages"}
      steady_tolerance: {type: number, default: 0.2, description: "largest relative change of v_avg between the halves of that window (quasi-steady: thin layers near h_stop creep by 10-20 % while their momentum balance holds to a few %)"}
      v_arrest: {type: number, default: 0.05, description: "a run whose v_avg falls below this (sqrt(g d_s)) has stopped"}
      bin_width: {type: number, default: 1.0, description: "stress bin width, d_s"}
      drag_bounds: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [0.5, 30.0], description: "search interval of c"}
      shear:
        type: object
        default: {}
        additionalProperties: false
        description: >
          plane-shear cells at imposed pressure (kind: shear scenes, workflow/rules/shear.smk): the
          monodisperse ones join the chutes in the fit of mu(I) and phi(I); mixtures are compared with it
        properties:
          enabled: {type: boolean, default: true, description: "false: mu(I) and phi(I) from the chutes alone, as before"}
          scenes_dir: {type: string, default: config/calibration/shear}
          mu_I_max:
            type: [number, "null"]
            default: 0.5
            description: >
              fit mu(I) to the points at I <= this (chutes and shear): the DEM's mu keeps rising beyond
              I ~ 0.5 (0.68 at I = 1 in the 2026-12-15 sweep) where the form saturates; phi(I) and the
              residuals cover every point. null: every point
  phi_composition_figures:
    type: array
    items: {type: string}
    default: [tern-3, tern-3-lnb]
    description: "DEM scenes (figure ids) whose comparison also runs the model with the composition-dependent phi_max"
  accuracy:
    type: object
    default: {}
    additionalProperties: false
    description: >
      accuracy and robustness (workflow/rules/accuracy.smk): the continuum solver's error against
      run time, the small DEM scale against a larger box and a second seed, the stiff suites
    properties:
      enabled: {type: boolean, default: true, description: "false: none of it in the default run"}
      scenes:
        type: array
        items: {type: string}
        default: [tern-1.5, binary-r2-fL0.50-solveL, tern-2-lnb]
        description: model cases (names) of the work-precision study; cases not in this run are skipped
      cells: {type: array, items: {type: integer, minimum: 8}, default: [36, 72, 144, 288], description: "grids; the reference has 4x the finest"}
      rtols: {type: array, items: {type: number}, default: [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7], description: "solver tolerances (atol = 1e-3 rtol)"}
      reference_rtol: {type: number, default: 1.0e-8}
      suites_dir: {type: string, default: config/suites}
      model_suite: {type: string, default: model-stiff, description: "scene file stem of the model suite"}
      dem_suite: {type: string, default: dem-stiff, description: "scene file stem of the DEM suite (runs only with dem: true)"}
      dem_scale:
        type: object
        default: {}
        additionalProperties: false
        description: "the small variant of one DEM scene against a larger box and a second seed (small variant only)"
        properties:
          enabled: {type: boolean, default: true}
          scene: {type: string, default: tern-1.5, description: "DEM scene (case name) whose small run is the reference"}
          t_end: {type: number, default: 150, description: "duration of the two extra runs (compared over the times both cover)"}
          larger_base: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [16, 16]}
          second_seed: {type: integer, default: 2}
  verdicts:
    type: object
    default: {}
    additionalProperties: false
    description: "verdicts of the DEM comparisons against their error budget (workflow/rules/verdicts.smk)"
    properties:
      z_threshold: {type: number, exclusiveMinimum: 0, default: 2.0, description: "z up to which a model agrees (2: within 2 sigma)"}
      small_scale_covers:
        type: array
        items: {type: string}
        default: []
        description: "scenes (figure ids) the DEM scale study's larger-box difference is carried for as the small-scale systematic; empty: every DEM case"
required: [scenes_dir, variant]
