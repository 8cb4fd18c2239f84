"""Compare a DEM case with its matched model: errors, facts for the captions, paper-style figures."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis import figures as fg
from analysis.compare import compare
from analysis.dem.tables import RunInfo, frames_near
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
out_dir = Path(out.errors).parent
model_dir, dem_dir = Path(inp.model_timeseries).parent, Path(inp.dem_timeseries).parent
summary = compare(model_dir, dem_dir, out_dir, name=snakemake.wildcards.case,
                  v_arrest=snakemake.config["calibration"]["v_arrest"])

runs = [json.loads(Path(p).read_text()) for p in inp.dem_runs]
model_run = json.loads(Path(inp.model_run).read_text())
facts = {
    "case": snakemake.wildcards.case,
    "variant": sc.variant,
    "parameters": sc.parameters.describe(),
    "calibrated": sc.parameters.calibrated,
    "base": sc.dem["base"],
    "depth": sc.depth,
    "t_end": sc.t_end,
    "start_shear": sc.start_shear,
    "seeds": len(runs),
    "dem_atoms": runs[0]["n_atoms"]["flowing"],
    "dem_wall_time_s": sum(r.get("wall_time_s_this_attempt", 0.0) for r in runs),
    "dem_ranks": runs[0].get("ranks", 1),
    "model_cells": model_run["cells"],
    "model_wall_time_s": model_run["wall_time_s"],
    "model_rhs_evaluations": model_run["rhs_evaluations"],
    "errors": {k: v for k, v in summary.items() if k != "scene"},
}
Path(out.facts).write_text(json.dumps(facts, indent=1))

names, d = sc.species_names, sc.diameters
dem_ts, dem_prof = pd.read_csv(inp.dem_timeseries), pd.read_csv(inp.dem_profiles)
mod_ts, mod_prof = pd.read_csv(inp.model_timeseries), pd.read_csv(inp.model_profiles)
restart = pd.read_csv(inp.restart_timeseries) if "restart_timeseries" in inp.keys() else None
fg.save(fg.ycom_figure(names, d, dem_ts, mod_ts, restart, title=snakemake.wildcards.case), out.ycom[:-4], snakemake.config["figure_formats"])
fg.save(fg.profiles_figure(names, d, dem_prof, mod_prof), out.profiles[:-4], snakemake.config["figure_formats"])
fg.save(fg.vavg_figure(dem_ts, mod_ts), out.vavg[:-4], snakemake.config["figure_formats"])
fg.save(fg.phi_profiles_figure(dem_prof, mod_prof), out.phi[:-4], snakemake.config["figure_formats"])

run_dir = Path(inp.dem_runs[0]).parent
info = RunInfo.read(run_dir)
colours = fg.species_colours(list(info.species), list(info.diameters))
type_colours = {t: colours[n] for n, t in zip(info.species, info.types)}
type_colours[info.base_type] = fg.BASE
times = [0.0, 0.5 * sc.t_end, sc.t_end]
frames = frames_near(run_dir, times)
titles = [f"t = {info.time(f.timestep):g}" for f in frames]
fg.save(fg.snapshots_figure(frames, titles, type_colours, info.base_surface_y), out.snapshots[:-4], snakemake.config["figure_formats"])
