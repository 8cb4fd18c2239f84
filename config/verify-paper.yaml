# The core set at the paper's size, where the small variant's set-up differences (an 8 x 8 box,
# 15 d_s deep) do not exist: each core scene's paper variant (20 x 20 base, 28 d_s deep, to
# t = 5000; tern-2-lnb restarted at t = 1000) with three seeds, the calibration at that size too.
# Three: the power rule (docs/verdicts.md, "Seeds sized by power") with the small runs' seed sd
# scaled by the square root of the sphere count (11.7 times as many: 0.26 -> 0.08 d_s on tern-1.5's
# y_com_L) asks for the fewest that give the test its degrees of freedom. tern-3-lnb is left out:
# its 100 x 100 x 50 box is about 190 core-hours a seed. A cluster run (README, "The cluster"):
#   snakemake --configfile config/config.yaml config/verify-paper.yaml --profile workflow/profiles/slurm
variant: paper
scenes: [tern-1.5, tern-2-snb, tern-2-comp, tern-2-lnb]
dem_cases: [tern-1.5, tern-2-snb, tern-2-comp-a, tern-2-lnb]
dem_seeds: 3
