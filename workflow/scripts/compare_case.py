"""Compare a DEM case with its matched model: errors, facts for the captions, paper-style figures
(analysis.case_report)."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis import figures as fg
from analysis.case_report import compare_case
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
report = compare_case(
    load_scene(inp.scene), snakemake.wildcards.case, Path(inp.model_timeseries).parent,
    Path(inp.dem_timeseries).parent, Path(out.errors).parent, inp.dem_runs, inp.model_run,
    restart_timeseries=pd.read_csv(inp.restart_timeseries) if "restart_timeseries" in inp.keys() else None,
    v_arrest=snakemake.config["calibration"]["v_arrest"])
Path(out.facts).write_text(json.dumps(report.facts, indent=1))
for name, figure in report.figures.items():
    fg.save(figure, getattr(out, name)[:-4], snakemake.config["figure_formats"])
