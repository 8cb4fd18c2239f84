"""The paper-style figures of a model-only case (lines only)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402

from analysis import figures as fg  # noqa: E402
from scene import load_scene  # noqa: E402

sc = load_scene(snakemake.input.scene)
ts = pd.read_csv(snakemake.input.timeseries)
prof = pd.read_csv(snakemake.input.profiles)
names, d = sc.species_names, sc.diameters
fg.save(fg.ycom_figure(names, d, model=ts, title=sc.name), snakemake.output.ycom[:-4])
fg.save(fg.profiles_figure(names, d, model=prof), snakemake.output.profiles[:-4])
fg.save(fg.vavg_figure(model=ts), snakemake.output.vavg[:-4])
