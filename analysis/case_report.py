"""One DEM case against its matched model: the comparison (:func:`analysis.compare.compare`),
the facts its captions quote, and its paper-style figures (the workflow's ``compare`` rule)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any, Mapping, Sequence

import pandas as pd

from analysis import figures as fg
from analysis.compare import compare_with_tables
from analysis.dem.tables import RunInfo, frames_near
from scene import Scene


@dataclasses.dataclass
class CaseReport:
    """What :func:`compare_case` gives: the comparison's ``facts`` (``facts.json``) and the
    ``figures`` by output name (``ycom``, ``profiles``, ``vavg``, ``phi``, ``snapshots``)."""

    facts: dict
    figures: dict[str, Any]


def case_facts(scene: Scene, case: str, dem_runs: Sequence[Mapping], model_run: Mapping, errors: Mapping) -> dict:
    """The facts of a comparison its captions quote: the case's set-up, the DEM's and the
    model's cost (``dem_runs``: each seed's ``complete.json``; ``model_run``: the model's
    ``run.json``) and the comparison's errors (its summary)."""
    return {
        "case": case,
        "variant": scene.variant,
        "parameters": scene.parameters.describe(),
        "calibrated": scene.parameters.calibrated,
        "base": scene.dem["base"],
        "depth": scene.depth,
        "t_end": scene.t_end,
        "start_shear": scene.start_shear,
        "seeds": len(dem_runs),
        "dem_atoms": dem_runs[0]["n_atoms"]["flowing"],
        "dem_wall_time_s": sum(r.get("wall_time_s_this_attempt", 0.0) for r in dem_runs),
        "dem_ranks": dem_runs[0].get("ranks", 1),
        "model_cells": model_run["cells"],
        "model_wall_time_s": model_run["wall_time_s"],
        "model_rhs_evaluations": model_run["rhs_evaluations"],
        "errors": {k: v for k, v in errors.items() if k != "scene"},
    }


def snapshots(scene: Scene, run_dir: str | Path):
    """Side views of a DEM run at the start, half-way and the end, one colour per species."""
    info = RunInfo.read(run_dir)
    frames = frames_near(run_dir, [0.0, 0.5 * scene.t_end, scene.t_end])
    titles = [f"t = {info.time(f.timestep):g}" for f in frames]
    return fg.snapshots_figure(frames, titles, fg.run_type_colours(info), info.base_surface_y)


def compare_case(scene: Scene, case: str, model_dir: str | Path, dem_dir: str | Path, out_dir: str | Path,
                 dem_run_files: Sequence[str | Path], model_run_file: str | Path,
                 restart_timeseries: pd.DataFrame | None = None, v_arrest: float | None = None) -> CaseReport:
    """Compare one DEM case with its matched model (the comparison's tables go to ``out_dir``)
    and give its facts and figures.

    ``dem_run_files``: each seed's ``complete.json`` (the first seed's run is drawn);
    ``model_run_file``: the model's ``run.json``; ``restart_timeseries``: the model restarted
    from the DEM, drawn with the y_com figure when given.
    """
    summary, (dem_ts, dem_prof), (mod_ts, mod_prof) = compare_with_tables(model_dir, dem_dir, out_dir, name=case,
                                                                           v_arrest=v_arrest)
    runs = [json.loads(Path(p).read_text()) for p in dem_run_files]
    facts = case_facts(scene, case, runs, json.loads(Path(model_run_file).read_text()), summary)
    names, d = scene.species_names, scene.diameters
    figures = {
        "ycom": fg.ycom_figure(names, d, dem_ts, mod_ts, restart_timeseries, title=case),
        "profiles": fg.profiles_figure(names, d, dem_prof, mod_prof),
        "vavg": fg.vavg_figure(dem_ts, mod_ts),
        "phi": fg.phi_profiles_figure(dem_prof, mod_prof),
        "snapshots": snapshots(scene, Path(dem_run_files[0]).parent),
    }
    return CaseReport(facts=facts, figures=figures)
