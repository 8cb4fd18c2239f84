"""The verdicts of one DEM case: its tables in, the verdict table (verdict and set-up rows), the
base slip and the band figure out (the workflow's ``verdicts_case`` rule writes them)."""

from __future__ import annotations

import dataclasses
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from analysis.accuracy.terms import base_slip, slip_excess, slip_excess_noise
from analysis.compare import rms

from . import rules
from .report import band_figure
from .kinematic import is_segregation_observable
from .rules import COUPLED, KINEMATIC, RESTARTED
from .setup import SETUP_COLUMNS, setup_effects, slip_limit_effects

#: every column of a case's verdict table, verdict rows and set-up rows alike
TABLE_COLUMNS = ("case", "model", *rules.VERDICT_COLUMNS[1:], *SETUP_COLUMNS, "base_slip_fraction",
                 "base_slip_excess")


@dataclasses.dataclass
class CaseVerdicts:
    """What :func:`judge_case` gives: ``table`` (a row per observable, then per profile, then
    the set-up rows), ``slip`` (:func:`analysis.accuracy.terms.base_slip` of the case) and
    ``figure`` (the band figure, :func:`analysis.verdicts.report.band_figure`)."""

    table: pd.DataFrame
    slip: pd.DataFrame
    figure: Any


def _at_times(band: pd.DataFrame | None, times: pd.Series) -> pd.DataFrame | None:
    """A model-side one-sigma table (band, numerical error) interpolated to ``times``."""
    if band is None:
        return None
    return pd.DataFrame({"t": times, **{c: np.interp(times, band["t"], band[c]) for c in band.columns if c != "t"}})


def _with_note(notes: Sequence[str], extra: str) -> list[str]:
    return ["; ".join(filter(None, [n if isinstance(n, str) else "", extra])) for n in notes]


def judge_case(case: str, species: Sequence[str], diameters: Sequence[float], *,
               model_ts: pd.DataFrame, band: pd.DataFrame, band_prof: pd.DataFrame, band_note: str,
               dem_ts: pd.DataFrame, dem_prof: pd.DataFrame,
               model_at_dem_ts: pd.DataFrame, model_at_dem_prof: pd.DataFrame,
               dem_seed_ts: Sequence[pd.DataFrame] | None = None,
               dem_seed_prof: Sequence[pd.DataFrame] | None = None,
               numerical: pd.DataFrame | None = None, numerical_prof: pd.DataFrame | None = None,
               scale_terms: Mapping[str, pd.DataFrame] | None = None,
               alpha: float | None = None, power_: float | None = None,
               slip_limit: float | None = None, figure: bool = True, model: str = COUPLED) -> CaseVerdicts:
    """Verdicts of one DEM case per observable and on its last profiles, and its set-up rows.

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
    dem_seed_ts, dem_seed_prof : sequence of DataFrame
        Each DEM seed's tables (``dem/seeds/<seed>/``); None: one seed, ``dem_ts`` and
        ``dem_prof`` themselves (refused when those hold several).
    numerical, numerical_prof : DataFrame, optional
        The model's numerical error at its grid (time series; profiles at the DEM's bins);
        None: not measured.
    scale_terms
        The DEM scale studies' tables by the case each was measured on
        (:func:`analysis.verdicts.setup.read_scale_terms`, :func:`~analysis.verdicts.setup.setup_effects`);
        None: not measured.
    alpha, power_, slip_limit : float, optional
        Config ``verdicts.significance``, ``verdicts.power`` and ``verdicts.slip_limit``
        (default: the config schema's).
    figure : bool
        Draw the band figure (False: ``figure`` None, e.g. for the mutation reruns).
    model : str
        The ``model`` column (:data:`analysis.verdicts.rules.COUPLED`: every observable and the
        set-up rows); :data:`~analysis.verdicts.rules.RESTARTED`, the coupled model restarted from
        the DEM's state: every observable and the slip limit's rows (the scale studies' are the
        coupled model's, measured from t = 0);
        :data:`~analysis.verdicts.rules.KINEMATIC`, the transport driven by the DEM's own flow: its
        segregation observables only (its flow is the DEM's), no set-up rows.
    """
    alpha = rules.significance() if alpha is None else alpha
    power_ = rules.power() if power_ is None else power_
    if slip_limit is None:
        slip_limit = float(rules.verdicts_default("slip_limit"))
    if dem_seed_ts is None or dem_seed_prof is None:
        if "n_seeds" in dem_ts and dem_ts["n_seeds"].max() > 1:
            raise ValueError(f"{case}: the DEM ran {int(dem_ts['n_seeds'].max())} seeds: the verdicts need each "
                             "seed's tables (dem/seeds/<seed>/)")
        dem_seed_ts, dem_seed_prof = [dem_ts], [dem_prof]
    at_dem, prof_at = model_at_dem_ts, model_at_dem_prof
    dem_mean = dem_ts.set_index(dem_ts["t"].round(9)).loc[at_dem["t"].round(9)].reset_index(drop=True)
    observables = rules.compared_observables(at_dem, dem_mean)
    kinematic = model == KINEMATIC
    if kinematic:
        observables = [obs for obs in observables if is_segregation_observable(obs)]
    # the model's no-slip base against the DEM's (the slip limit), its seed noise from each seed's
    slip = base_slip(dem_prof, dem_ts, prof_at)
    excess = slip_excess(slip)
    effects = []
    if model == COUPLED:        # the scale studies compare runs from t = 0 with the model's own flow
        level = {obs: rms(dem_mean[obs].to_numpy(dtype=float)) for obs in observables}
        effects = setup_effects(case, observables, level, scale_terms=scale_terms, alpha=alpha)
    if not kinematic:           # a slipping base limits the flow verdicts of every no-slip model
        excess_noise = slip_excess_noise(dem_seed_prof, dem_seed_ts, prof_at)
        effects += slip_limit_effects(observables, excess, excess_noise, len(dem_seed_ts), slip_limit)
    series = rules.case_verdicts(case, at_dem, dem_seed_ts, _at_times(band, at_dem["t"]),
                                 _at_times(numerical, at_dem["t"]), effects, observables, alpha=alpha, power_=power_)
    # the concentration profiles at the last profile time (the steady profiles of a long run)
    profiles = rules.profile_verdicts(case, prof_at, dem_seed_prof, dem_ts, band_prof, numerical_prof, alpha=alpha,
                                      power_=power_)
    verdicts = pd.concat([series, profiles], ignore_index=True)
    if band_note:
        verdicts["note"] = _with_note(verdicts["note"], f"calibration band: {band_note}")
    setup_rows = pd.DataFrame([e.as_row(case) for e in effects])
    table = pd.concat([verdicts, setup_rows], ignore_index=True).reindex(columns=list(TABLE_COLUMNS))
    table["model"] = model
    table["n_seeds"] = len(dem_seed_ts)
    # the base slip is the DEM's against the coupled model's shape (the kinematic model's flow is the DEM's)
    table["base_slip_fraction"] = float(np.nanmax(slip["slip_fraction"])) if len(slip) else float("nan")
    table["base_slip_excess"] = excess if not kinematic else float("nan")
    fig = None
    if figure:
        fig = band_figure(species, diameters, dem_ts, model_ts, band, title=case,
                          dem_prof=dem_prof, model_prof_at=prof_at, band_prof=band_prof)
    return CaseVerdicts(table=table, slip=slip, figure=fig)
