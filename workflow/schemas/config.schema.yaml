$schema: "https://json-schema.org/draft/2020-12/schema"
description: workflow configuration (config/config.yaml); scenes have their own schema in scene/scene.schema.yaml
type: object
additionalProperties: false
properties:
  scenes_dir:
    type: string
    default: config/scenes
    description: folder of the scene files (one file per paper figure, schema scene/scene.schema.yaml)
  scenes:
    type: array
    items: {type: string}
    default: []
    description: scene file stems to run; empty means every file in scenes_dir
  dem_cases:
    type: array
    items: {type: string}
    default: []
    description: "case names (of the selected files) whose DEM runs; empty: every DEM case. The others are model cases only"
  dem_seeds:
    type: [integer, object, "null"]
    minimum: 1
    additionalProperties: {type: integer, minimum: 1}
    default: null
    description: "seeds 1..N instead of each scene's own: N for every DEM case at this variant (config/verify-paper.yaml: the power rule's count at the paper's size), or {scene name: N} for those named (config/verify.yaml: tern-3-lnb's restart)"
  variant:
    type: string
    enum: [small, paper]
    default: small
    description: >
      DEM size: small (each scene's dem.small variant, sized for two cores) or paper (the paper's
      boxes and times: a cluster job, workflow/profiles/slurm)
  dem:
    type: boolean
    default: true
    description: "false: model scenes only, no DEM jobs (no LAMMPS, no calibration runs, no comparisons)"
  lmp:
    type: string
    default: lmp
    description: LAMMPS binary
  figure_formats:
    type: array
    items: {type: string, enum: [png, pdf, svg]}
    contains: {const: png}
    default: [png]
    description: >
      file formats of every figure; png is the one the report shows, add pdf or svg for
      vector copies next to it (each costs about as much again as the png)
  calibration:
    type: object
    default: {}
    # the analysis's settings (steady test, v_arrest, stress bins, drag bounds) and their defaults
    # are owned by analysis/calibration/calibration.schema.yaml; this section adds the workflow's own
    $ref: "../../analysis/calibration/calibration.schema.yaml#/$defs/settings"
    unevaluatedProperties: false
    description: >
      calibration of mu_s, mu_m, I0, phi_max, beta, a, c (and chi_phi) from this run's own DEM
      (workflow/rules/calibration.smk); the DEM comparisons of the default run use the refitted set
    properties:
      enabled: {type: boolean, default: true, description: "false: the DEM comparisons use the committed set"}
      scenes_dir: {type: string, default: config/calibration, description: "folder of the calibration chutes' scene files"}
      shear:
        type: object
        default: {}
        additionalProperties: false
        description: >
          plane-shear cells at imposed pressure (kind: shear scenes, workflow/rules/shear.smk): the
          monodisperse ones join the chutes in the fit of mu(I) and phi(I); mixtures are compared with it
        properties:
          enabled: {type: boolean, default: true, description: "true: the Lees-Edwards sweep (I from 0.002 to about 1) carries mu(I) and phi(I), the chutes named in `chutes` join it; false: mu(I) and phi(I) from every chute of config/calibration alone (I <= 0.3: mu_m and I0 undetermined)"}
          chutes:
            type: [array, "null"]
            items: {type: string}
            default: [calib-mono-th24, calib-mono-th25, calib-mono-th26]
            description: >
              the monodisperse calibration chutes (case names) that run beside the cells: they give
              a (P/sigma_yy against tan theta) and test the cells' mu(I) in a flowing layer. The
              21-23 deg chutes are left out by default: the cells cover their I (0.06-0.14), and
              they are the calibration's slowest runs (to t = 250, about twice the cost of a 24-26 deg
              chute). null: every chute. The binary chute always runs (c).
          min_steady_angles: {type: integer, minimum: 2, default: 2, description: "with the cells, fewer steady chute angles than this: no set is written (a needs two)"}
          scenes_dir: {type: string, default: config/calibration/shear, description: "folder of the shear cells' scene files (kind: shear)"}
          mu_I_max:
            type: [number, "null"]
            default: null
            description: >
              fit mu(I) to the points at I <= this only (chutes and shear); phi(I) and the residuals
              cover every point. null (default): every point: the Lees-Edwards cells saturate and the
              form follows them over the whole sweep (docs/calibration.md)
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
      reference_rtol: {type: number, default: 1.0e-8, description: "rtol of the work-precision study's reference runs (4x the finest grid)"}
      suites_dir: {type: string, default: config/suites, description: "folder of the stiff/extreme suites' scene files"}
      model_suite: {type: string, default: model-stiff, description: "scene file stem of the model suite"}
      dem_suite: {type: string, default: dem-stiff, description: "scene file stem of the DEM suite (runs only with dem: true)"}
      dem_scale:
        type: object
        default: {}
        additionalProperties: false
        description: "the small variant of DEM scenes against a larger box, the paper's depth (with and without start-up shear) and a second seed, one study per scene (small variant only; results/accuracy/dem_scale/<case>/)"
        properties:
          enabled: {type: boolean, default: true, description: "false: no DEM scale study (the verdicts then carry no small-scale terms)"}
          scenes:
            type: array
            items: {type: string}
            default: [tern-1.5]
            description: "DEM scenes (case names) whose small runs are the references, each a study of its own (those of the run set; others are left out); each case's verdicts carry the effects measured on itself (config/verify.yaml: the core set)"
          t_end: {type: number, default: 150, description: "duration of the extra runs (compared over the times both cover)"}
          t_min: {type: number, default: 0, minimum: 0, description: "the small-scale terms compare the model-minus-DEM differences from this time on"}
          larger_base: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [16, 16], description: "[Lx, Lz] (d_s) of the larger-box run: the box term of the verdicts"}
          seeds: {type: integer, minimum: 1, default: 1, description: "DEM seeds of each changed run (the reference's first ones; its own seeds are the other side): an effect is resolved only with 3 a side (config/verify.yaml)"}
          second_seed: {type: integer, default: 2, description: "a run of the reference with this seed, unless the reference runs it itself (its own seeds then give the seed spread)"}
          paper_depth: {type: boolean, default: true, description: "a run at the scene's paper depth (small base, start-up shear kept): the depth term of the verdicts"}
          no_start_shear: {type: boolean, default: true, description: "the paper-depth run again without start-up shear (the start-shear term, where that layer flows without it); needs paper_depth"}
      base_roughness:
        type: object
        default: {}
        additionalProperties: false
        description: "the base study: the core DEM scenes on other bases (small variant only), each run with its matched model: slip at the base, the DEM's flow speed, the comparison and the cost against base kind (results/accuracy/base_roughness/)"
        properties:
          enabled: {type: boolean, default: true, description: "false: no base study (each case's own slip is still checked against verdicts.slip_limit)"}
          scenes:
            type: array
            items: {type: string}
            default: [tern-1.5, tern-2-snb, tern-2-comp-a, tern-2-lnb]
            description: "DEM scenes (case names) of the study (those of the run set; others are left out); each runs on its own base and on every base of 'bases', short runs of the study's seeds"
          seeds: {type: integer, minimum: 1, default: 1, description: "DEM seeds of each of the study's runs (the scene's first ones; config/verify.yaml: 3)"}
          t_end: {type: number, default: 150, description: "duration of the study's runs"}
          bases:
            type: array
            minItems: 1
            default: [{d: 1.0, layers: 1.0}, {d: 1.0, layers: 2.0}]
            description: "the other bases each scene runs on besides its own, each a dem.base_roughness: d in d_s or 'largest' (the largest species' diameter), layers in base diameters; default a single layer of d_s spheres (the base before 2026-12-24) and two layers of them"
            items:
              type: object
              additionalProperties: false
              required: [d, layers]
              properties:
                d: {oneOf: [{type: number, exclusiveMinimum: 0}, {const: largest}]}
                layers: {type: number, exclusiveMinimum: 0}
  verdicts:
    type: object
    default: {}
    additionalProperties: false
    description: "verdicts of the DEM comparisons against their error budget (workflow/rules/verdicts.smk)"
    properties:
      significance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.05, description: "level of the two-sided t test of each verdict (model error zero): deviates where |E| > k u_val, k = t_{1 - significance/2} (docs/verdicts.md)"}
      power: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.8, description: "power at which each verdict states the smallest model error it detects (agrees within +-X; inconclusive where X is above half the DEM signal)"}
      small_scale_covers:
        type: array
        items: {type: string}
        default: []
        description: "scenes (figure ids) whose verdicts show the DEM scale study's set-up rows (larger base, paper depth, no start-up shear: results/accuracy/dem_scale/<case>/small_scale.csv); empty: every DEM case. Each study's case carries its own effect; another case an effect only where two studies agree on it"
      recorded_scale_studies: {type: string, default: config/setup_effects/dem_scale, description: "folder of recorded DEM scale studies (scripts/record_scale_study.py after config/verify.yaml; relative to the working directory, else to the workflow): a case whose DEM set-up digest equals its record's carries the recorded effects as its set-up rows where the study does not run for it; empty string: none"}
      kinematic:
        type: boolean
        default: true
        description: "also judge the segregation on the DEM's own flow: the same species transport driven by the DEM seed mean's v(y, t), phi(y, t) and h(t) (results/<case>/dem/flow.csv; model.velocity: given), its y_com and f_i rows (model 'segregation given the DEM flow') beside the coupled model's and what the pair says (workflow/rules/kinematic.smk)"
      slip_limit:
        type: number
        minimum: 0
        default: 0.03
        description: "largest slip of a case's DEM at its base for which its flow (v_avg, h) gets a verdict: the DEM velocity of the first bin above the base over its surface velocity, beyond the no-slip model's, the largest over the profile times; above it those rows are set-up limited (a base_slip_limit finding) and the segregation is judged alone"
required: [scenes_dir, variant]
