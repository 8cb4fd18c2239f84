"""Bin the DEM runs of a case (all seeds) into timeseries.csv and profiles.csv."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

from analysis import dem  # noqa: E402
from analysis.spanwise import SpanwiseSpec  # noqa: E402
from scene import load_scene  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

sc = load_scene(snakemake.input.scene)
runs = [Path(p).parent for p in snakemake.input.runs]
settings = dem.Settings.from_scene(sc, SpanwiseSpec())
meta = dem.analyse_runs(runs, settings, Path(snakemake.output.timeseries).parent)
print(f"{len(runs)} seed(s), {meta['frames']} frames", file=sys.stderr)
