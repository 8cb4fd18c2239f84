# Workflow configuration (validated by workflow/schemas/config.schema.yaml, which also gives
# the defaults). Scenes are in config/scenes/, one file per paper figure.
scenes_dir: config/scenes
# scene files to run (file stems); empty: all of scenes_dir
scenes: []
# DEM size: small (default, sized for two cores) or paper (the paper's boxes and times; cluster)
variant: small
# false: model scenes only, no DEM jobs
dem: true
