# Workflow configuration (validated by workflow/schemas/config.schema.yaml, which also gives
# the defaults). Scenes are in config/scenes/, one file per paper figure.
scenes_dir: config/scenes
# scene files to run (file stems); empty: all of scenes_dir
scenes: []
# DEM size: small (default, sized for two cores) or paper (the paper's boxes and times; cluster)
variant: small
# false: model scenes only, no DEM jobs
dem: true
# calibration from this run's own DEM (config/calibration/ scenes); the DEM comparisons use
# the refitted set results/calibration/parameters.yaml, the model-only scenes the committed one
calibration:
  enabled: true
  scenes_dir: config/calibration
  min_steady_angles: 4
  steady_fraction: 0.3
  steady_tolerance: 0.2
# accuracy: the continuum solver's error against run time on these model cases, the small DEM
# scale against a larger box and a second seed, and the stiff/extreme suites of config/suites/
# (workflow/rules/accuracy.smk; every setting and its default in the config schema)
accuracy:
  enabled: true
  scenes: [tern-1.5, binary-r2-fL0.50-solveL, tern-2-lnb]
  # the DEM set-up studies (box, depth, start-up shear, base) run with config/verify.yaml, three
  # seeds a side: with the default one they resolve no effect and cost an hour of DEM
  dem_scale: {enabled: false}
  base_roughness: {enabled: false}
