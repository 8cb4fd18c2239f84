"""The small-scale DEM run of a scene against a larger box, the paper's depth (with and without
start-up shear) and a second seed, with DEM costs; and the verdicts' small-scale terms."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis import figures as fg
from analysis.accuracy.study import dem_scale_differences, model_minus_dem, small_scale_terms_of
from analysis.accuracy.figures import dem_scale_figure, small_scale_figure
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out, par = snakemake.input, snakemake.output, snakemake.params
sc = load_scene(inp.scene)
ref_dir = Path(inp.ref_timeseries).parent
variants = {label: (Path(ts).parent, [run]) for label, ts, run in zip(par.labels, inp.timeseries, inp.runs)}
# DEM against DEM only at the reference's depth (a deeper layer's y_com is another quantity)
same_depth = {label: v for label, v in variants.items() if not label.startswith("paper depth")}
table = dem_scale_differences((ref_dir, inp.ref_runs), same_depth, Path(out.table).parent / "compare")
table.to_csv(out.table, index=False, float_format="%.6g")
Path(out.facts).write_text(json.dumps({"case": par.reference, "rows": table.to_dict(orient="records")},
                                      indent=1, default=str))
# the terms: each run's model-minus-DEM difference, variant against baseline
runs = {"small (reference)": (ref_dir, Path(inp.ref_model).parent)}
for label, model_ts in zip(par.term_labels, inp.models):
    runs[label] = (variants[label][0], Path(model_ts).parent)
terms = [tuple(t) for t in par.terms]
differences = {label: model_minus_dem(*dirs) for label, dirs in runs.items()}
small_scale_terms_of(differences, terms, t_min=par.t_min).to_csv(out.terms, index=False, float_format="%.6g")
dem_runs = {"small (reference)": pd.read_csv(inp.ref_timeseries),
            **{lab: pd.read_csv(Path(d) / "timeseries.csv") for lab, (d, _) in same_depth.items()}}
t_max = min(ts["t"].max() for ts in dem_runs.values())
dem_runs = {k: v[v["t"] <= t_max + 1e-9] for k, v in dem_runs.items()}
fg.save(dem_scale_figure(sc.species_names, sc.diameters, dem_runs), out.figure[:-4], snakemake.config["figure_formats"])
t_max = min(d.index.max() for d in differences.values())
differences = {k: d[d.index <= t_max + 1e-9] for k, d in differences.items()}
fg.save(small_scale_figure(sc.species_names, sc.diameters, differences, terms),
        out.terms_figure[:-4], snakemake.config["figure_formats"])
print(table.to_string(), file=sys.stderr)
