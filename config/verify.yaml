# The set-up studies with three DEM seeds a side, so that a box, depth, start-up shear or base
# effect can be resolved (docs/verdicts.md, "Set-up effects"): on top of the default config,
#   snakemake --configfile config/config.yaml config/verify.yaml
# The scene runs keep their seeds (tern-1.5: six); each changed run gets two more.
accuracy:
  dem_scale: {seeds: 3}
  base_roughness: {seeds: 3}
