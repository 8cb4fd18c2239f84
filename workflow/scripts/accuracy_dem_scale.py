"""The small-scale DEM run of a scene against a larger box and a second seed, with DEM costs."""

import json
import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402

from analysis import figures as fg  # noqa: E402
from analysis.accuracy import dem_scale_differences  # noqa: E402
from analysis.accuracy_figures import dem_scale_figure  # noqa: E402
from scene import load_scene  # noqa: E402

inp = snakemake.input
labels = snakemake.params.labels
sc = load_scene(inp.scene)
ref_dir = Path(inp.ref_timeseries).parent
variants = {label: (Path(ts).parent, [run]) for label, ts, run in zip(labels, inp.timeseries, inp.runs)}
table = dem_scale_differences((ref_dir, inp.ref_runs), variants, Path(snakemake.output.table).parent / "compare")
table.to_csv(snakemake.output.table, index=False, float_format="%.6g")
Path(snakemake.output.facts).write_text(json.dumps({"case": snakemake.params.reference, "rows": table.to_dict(orient="records")},
                                                   indent=1, default=str))
runs = {"small (reference)": pd.read_csv(inp.ref_timeseries), **{lab: pd.read_csv(ts) for lab, ts in zip(labels, inp.timeseries)}}
t_max = min(ts["t"].max() for ts in runs.values())
runs = {k: v[v["t"] <= t_max + 1e-9] for k, v in runs.items()}
fg.save(dem_scale_figure(sc.species_names, sc.diameters, runs), snakemake.output.figure[:-4], snakemake.config["figure_formats"])
print(table.to_string(), file=sys.stderr)
