"""Bin the DEM runs of a case (all seeds) into timeseries.csv and profiles.csv."""

import sys
from pathlib import Path

from analysis.dem import tables as dem
from analysis.dem.spanwise import SpanwiseSpec
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

sc = load_scene(snakemake.input.scene)
runs = [Path(p).parent for p in snakemake.input.runs]
settings = dem.Settings.from_scene(sc, SpanwiseSpec())
meta = dem.analyse_runs(runs, settings, Path(snakemake.output.timeseries).parent)
print(f"{len(runs)} seed(s), {meta['frames']} frames", file=sys.stderr)
