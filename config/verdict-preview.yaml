# A quick real verdict: one core-set scene (three seeds) with its base study, the committed
# parameter set (no calibration run), no scale study (it runs on tern-1.5). On top of the default:
#   snakemake --cores 2 --configfile config/config.yaml config/verdict-preview.yaml -- \
#       results/verdicts.csv results/accuracy/base_roughness/roughness.png
scenes: [tern-2-lnb]
calibration: {enabled: false}
