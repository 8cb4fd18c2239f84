"""The DEM scale study of one scene: its small DEM run against a larger box, the paper's depth
(with and without start-up shear) and a second seed, and the verdicts' small-scale terms
(the workflow's ``accuracy_dem_scale`` rule)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Mapping, Sequence

import pandas as pd

from . import figures
from .study import dem_scale_differences, model_minus_dem, small_scale_terms_of, up_to_time

#: the label of the reference run (the scene's small variant)
REFERENCE = "small (reference)"


@dataclasses.dataclass
class DemScaleStudy:
    """What :func:`dem_scale_study` gives: the DEM-against-DEM ``table`` (and its ``facts``),
    the small-scale ``terms`` and the two figures."""

    table: pd.DataFrame
    facts: dict
    terms: pd.DataFrame
    figure: Any
    terms_figure: Any


def dem_scale_study(species: Sequence[str], diameters: Sequence[float], case: str,
                    reference: tuple[str | Path, Sequence[str | Path], str | Path],
                    variants: Mapping[str, tuple[str | Path, Sequence[str | Path]]],
                    term_models: Mapping[str, str | Path], terms: Sequence[tuple[str, str, str]],
                    t_min: float, compare_dir: str | Path) -> DemScaleStudy:
    """The study (module doc).

    Parameters
    ----------
    species, diameters, case
        The scene's species and diameters and the reference case's name.
    reference : (dem_dir, run_files, model_dir)
        The small run's DEM tables, its seeds' ``complete.json`` and its matched model.
    variants : mapping label -> (dem_dir, run_files)
        The variant runs; those labelled ``paper depth ...`` are compared with the reference
        through the model only (a deeper layer's y_com is another quantity).
    term_models : mapping label -> model_dir
        The matched model of each term's variant run.
    terms : sequence of (term, variant_label, baseline_label)
        The small-scale terms (:func:`analysis.accuracy.study.small_scale_terms_of`).
    t_min : float
        Terms are measured from this time on.
    compare_dir : path
        Where the DEM-against-DEM comparisons are written.
    """
    ref_dir, ref_runs, ref_model = reference
    same_depth = {label: v for label, v in variants.items() if not label.startswith("paper depth")}
    table = dem_scale_differences((ref_dir, ref_runs), same_depth, compare_dir)
    facts = {"case": case, "rows": table.to_dict(orient="records")}
    # the terms: each run's model-minus-DEM difference, variant against baseline
    runs = {REFERENCE: (Path(ref_dir), Path(ref_model))}
    for label, model_dir in term_models.items():
        runs[label] = (Path(variants[label][0]), Path(model_dir))
    differences = {label: model_minus_dem(*dirs) for label, dirs in runs.items()}
    term_table = small_scale_terms_of(differences, terms, t_min=t_min)
    dem_runs = {REFERENCE: pd.read_csv(Path(ref_dir) / "timeseries.csv"),
                **{lab: pd.read_csv(Path(d) / "timeseries.csv") for lab, (d, _) in same_depth.items()}}
    t_max = min(ts["t"].max() for ts in dem_runs.values())
    dem_runs = {k: up_to_time(v, t_max) for k, v in dem_runs.items()}
    figure = figures.dem_scale_figure(species, diameters, dem_runs)
    t_max = min(d.index.max() for d in differences.values())
    differences = {k: d[d.index <= t_max + 1e-9] for k, d in differences.items()}
    terms_figure = figures.small_scale_figure(species, diameters, differences, terms)
    return DemScaleStudy(table=table, facts=facts, terms=term_table, figure=figure, terms_figure=terms_figure)
