"""The small-scale DEM run of one reference scene (a scene of accuracy.dem_scale.scenes) against a
larger box, the paper's depth (with and without start-up shear) and a second seed, with DEM costs;
and the small-scale terms of that scene's verdicts (analysis.accuracy.dem_scale)."""

import json
import sys
from pathlib import Path

from analysis import figures as fg
from analysis.accuracy.dem_scale import dem_scale_study
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out, par = snakemake.input, snakemake.output, snakemake.params
sc = load_scene(inp.scene)
study = dem_scale_study(
    sc.species_names, sc.diameters, par.reference,
    reference=(Path(inp.ref_timeseries).parent, inp.ref_runs, Path(inp.ref_model).parent),
    variants={label: (Path(ts).parent, [run]) for label, ts, run in zip(par.labels, inp.timeseries, inp.runs)},
    term_models={label: Path(model_ts).parent for label, model_ts in zip(par.term_labels, inp.models)},
    terms=[tuple(t) for t in par.terms], t_min=par.t_min, compare_dir=Path(out.table).parent / "compare")
study.table.to_csv(out.table, index=False, float_format="%.6g")
Path(out.facts).write_text(json.dumps(study.facts, indent=1, default=str))
study.terms.to_csv(out.terms, index=False, float_format="%.6g")
fg.save(study.figure, out.figure[:-4], snakemake.config["figure_formats"])
fg.save(study.terms_figure, out.terms_figure[:-4], snakemake.config["figure_formats"])
print(study.table.to_string(), file=sys.stderr)
