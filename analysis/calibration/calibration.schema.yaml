$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  How the calibration judges and averages its DEM runs (analysis.calibration.settings.Settings). This file
  owns these settings' defaults and meanings; the workflow's config schema
  (workflow/schemas/config.schema.yaml, section calibration) takes them by $ref, so
  config/config.yaml sets them and the analysis run alone uses the same defaults.
# under $defs (referenced as #/$defs/settings): a subschema without its own $schema keeps the
# referencing validator (Snakemake's, which fills defaults) instead of a plain one
$defs:
  settings:
    type: object
    properties:
      min_steady_angles: {type: integer, minimum: 4, default: 4, description: "fewer steady monodisperse angles: no set is written"}
      steady_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.3, description: "last fraction of each run: steady test and averages"}
      steady_tolerance: {type: number, default: 0.2, description: "largest relative change of v_avg between the halves of that window (quasi-steady: thin layers near h_stop creep by 10-20 % while their momentum balance holds to a few %)"}
      v_arrest: {type: number, default: 0.05, description: "a run whose v_avg falls below this (sqrt(g d_s)) has stopped (also the DEM comparison's dem_flow: arrested)"}
      bin_width: {type: number, default: 1.0, description: "stress bin width, d_s"}
      blocks_per_seed: {type: integer, minimum: 2, default: 4, description: "time blocks of each seed's steady window: a case's mu, I and phi are their mean, the standard errors their spread (analysis.calibration.bulk.case_point)"}
      drag_bounds: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [0.5, 30.0], description: "search interval of c"}
