# The set-up studies with three DEM seeds a side, so that a box, depth, start-up shear or base
# effect can be resolved (docs/verdicts.md, "Set-up effects"): the scale study (16 x 16 box,
# paper depth, no start-up shear) on each scene of the core set, so that each case's verdicts
# carry the effects measured on itself, and the base study on tern-3-lnb too (its short runs
# take 15 min each, too long for the default run): on top of the default config,
#   snakemake --configfile config/config.yaml config/verify.yaml
# The scene runs keep their seeds (tern-1.5: four); each changed run has seeds 1-3, and so has
# tern-3-lnb (one seed in the default config's one_seed target), whose model restarted from the
# DEM's seed-mean state at t = 300 gets verdicts here (#33 item 4; its scene file). Afterwards
#   python scripts/record_scale_study.py results --command "the command above"
# keeps each scene's study in config/setup_effects/dem_scale/, whose effects the default run's
# verdicts then carry as set-up rows while the scene's DEM set-up stays the same.
dem_seeds: {tern-3-lnb: 3}
accuracy:
  dem_scale:
    enabled: true
    seeds: 3
    scenes: [tern-1.5, tern-2-snb, tern-2-comp-a, tern-2-lnb]
  base_roughness:
    enabled: true
    seeds: 3
    scenes: [tern-1.5, tern-2-snb, tern-2-comp-a, tern-2-lnb, tern-3-lnb]
