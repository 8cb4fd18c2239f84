"""The verdicts of one DEM case: its tables in, the verdict table, the base slip and the band
figure out (the workflow's ``verdicts_case`` rule writes them)."""

from __future__ import annotations

import dataclasses
from typing import Any, Sequence

import numpy as np
import pandas as pd

from analysis.accuracy.terms import base_slip, slip_excess

from . import rules
from .report import band_figure


@dataclasses.dataclass
class CaseVerdicts:
    """What :func:`judge_case` gives: ``table`` (a row per observable, then per profile),
    ``slip`` (:func:`analysis.accuracy.terms.base_slip` of the case) and ``figure`` (the
    band figure, :func:`analysis.verdicts.report.band_figure`)."""

    table: pd.DataFrame
    slip: pd.DataFrame
    figure: Any


def _band_at(band: pd.DataFrame, times: pd.Series) -> pd.DataFrame:
    """The model's calibration band interpolated to ``times``."""
    return pd.DataFrame({"t": times, **{c: np.interp(times, band["t"], band[c]) for c in band.columns if c != "t"}})


def _with_note(notes: Sequence[str], extra: str) -> list[str]:
    return ["; ".join(filter(None, [n, extra])) for n in notes]


def judge_case(case: str, species: Sequence[str], diameters: Sequence[float], *,
               model_ts: pd.DataFrame, band: pd.DataFrame, band_prof: pd.DataFrame, band_note: str,
               dem_ts: pd.DataFrame, dem_prof: pd.DataFrame,
               model_at_dem_ts: pd.DataFrame, model_at_dem_prof: pd.DataFrame,
               scale_terms: pd.DataFrame | None = None, base_terms: pd.DataFrame | None = None,
               threshold: float | None = None, slip_threshold: float | None = None) -> CaseVerdicts:
    """Verdicts of one DEM case per observable and on its last profiles.

    Parameters
    ----------
    case, species, diameters
        The case's name, species names and diameters (d_s).
    model_ts, band, band_prof, band_note
        The model's time series, its one-sigma calibration band (time series, and at the
        DEM's profile bins) and the band's note (empty: none).
    dem_ts, dem_prof
        The DEM's tables (seed mean and sd).
    model_at_dem_ts, model_at_dem_prof
        The model at the DEM's times and bins as the comparison computed it
        (:func:`analysis.compare.model_at_dem`).
    scale_terms : DataFrame, optional
        The DEM scale study's small-scale terms (:func:`analysis.accuracy.study.small_scale_terms`);
        None: not measured for this case (the terms are NaN).
    base_terms : DataFrame, optional
        The no-slip check's base term (:func:`analysis.accuracy.study.base_roughness_term_of`),
        carried where the case's own slip excess is above ``slip_threshold``.
    threshold, slip_threshold : float, optional
        Config ``verdicts.z_threshold`` and ``verdicts.base_slip_threshold`` (default: the
        config schema's).
    """
    if slip_threshold is None:
        slip_threshold = float(rules.verdicts_default("base_slip_threshold"))
    at_dem, prof_at = model_at_dem_ts, model_at_dem_prof
    dem_ts = dem_ts.set_index(dem_ts["t"].round(9)).loc[at_dem["t"].round(9)].reset_index(drop=True)
    observables = rules.compared_observables(at_dem, dem_ts)
    # the small-scale terms, each measured once (the DEM scale study) and carried separately; all
    # NaN (not measured) where the study does not cover this case
    no_terms = pd.DataFrame(columns=["observable", "value", "unit", "term"])
    systematic = rules.small_scale_systematics(no_terms if scale_terms is None else scale_terms, dem_ts, observables)
    # the model's no-slip base against the DEM's, per case; where the excess is above the
    # threshold, the no-slip check's measured base term joins the budget
    slip = base_slip(dem_prof, dem_ts, prof_at)
    excess = slip_excess(slip)
    base_note = ""
    if base_terms is not None:
        carried, base_note = rules.base_slip_systematics(base_terms, dem_ts, observables, excess, slip_threshold)
        systematic.update(carried)
    table = rules.case_verdicts(case, at_dem, dem_ts, _band_at(band, at_dem["t"]), systematic, observables,
                                threshold=threshold)
    if base_note:
        table["note"] = _with_note(table["note"], base_note)
    # the concentration profiles at the last profile time (the steady profiles of a long run)
    table = pd.concat([table, rules.profile_verdicts(case, prof_at, dem_prof, dem_ts, band_prof, threshold=threshold)],
                      ignore_index=True)
    table["base_slip_fraction"] = float(np.nanmax(slip["slip_fraction"])) if len(slip) else float("nan")
    table["base_slip_excess"] = excess
    if band_note:
        table["note"] = _with_note(table["note"], f"calibration band: {band_note}")
    figure = band_figure(species, diameters, dem_ts, model_ts, band, title=case,
                         dem_prof=dem_prof, model_prof_at=prof_at, band_prof=band_prof)
    return CaseVerdicts(table=table, slip=slip, figure=figure)
