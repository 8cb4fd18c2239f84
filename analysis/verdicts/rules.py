"""Verdicts: a model-minus-DEM difference read against its error budget.

Each compared observable ``q(t)`` (``y_com`` of a species, ``v_avg``, ``phi_avg``, ``h``) gets

- the difference ``d(t) = q_model(t) - q_DEM(t)`` at the DEM's times (RMS and maximum of |d|);
- the budget: one-sigma terms at the same times, each named, e.g.
  ``dem_seeds`` (standard error of the DEM seed mean, ``sd / sqrt(n_seeds)``),
  ``calibration`` (the model's one-sigma band from the parameter covariance) and
  ``small_scale_box``, ``small_scale_depth``, ``small_scale_start_shear`` (measured systematics
  of the small DEM variant: what a larger base, the paper's depth and no start-up shear change in
  the model-minus-DEM difference, :func:`analysis.accuracy.study.small_scale_terms`) and ``base_slip``
  (what going from the most- to the least-slipping base changes in it, carried where the DEM
  slips at its base, in proportion to that slip: :func:`analysis.accuracy.study.base_roughness_term_of`);
  the combined sigma is
  their root sum of squares, ``sigma(t) = sqrt(sum_k s_k(t)^2)`` (terms taken as independent);
- ``z = RMS_t d / RMS_t sigma``: about 1 for a model that differs from the DEM by noise of
  the stated size, growing with a real discrepancy. RMS over the run, not the maximum, so that
  a long run of correlated frames is not a multiple-comparison trap; and the sigma pooled over
  time rather than ``d/sigma`` per frame, since a seed sd from a few seeds is itself noisy and
  ``1/sigma`` of it is biased high (3x in the mean square for 4 seeds);
- the verdict: ``inconclusive`` when the DEM signal is not significant, i.e. not larger than
  twice its own uncertainty (for ``y_com`` the RMS over time of the change since ``t = 0``;
  for a level such as ``v_avg`` its RMS), or the DEM's own uncertainty is not measured (one
  seed: a difference could then be the reference's noise); else ``agrees``
  when ``z`` is at most the threshold (config ``verdicts.z_threshold``, :func:`z_threshold`)
  and ``deviates`` beyond, naming the largest term (the one whose reduction
  would sharpen the verdict most).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from analysis.accuracy.terms import BASE_TERMS, SMALL_SCALE_TERMS
from analysis.compare import rms
from scene import read_yaml

AGREES, DEVIATES, INCONCLUSIVE = "agrees", "deviates", "inconclusive"
#: the workflow's config schema: its ``verdicts`` section owns the verdicts' settings and defaults
CONFIG_SCHEMA = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


@functools.lru_cache(maxsize=None)
def verdicts_default(key: str) -> Any:
    """Default of the config's ``verdicts.<key>`` (``z_threshold``, ``base_slip_threshold``),
    read from the config schema, its one owner."""
    return read_yaml(CONFIG_SCHEMA)["properties"]["verdicts"]["properties"][key]["default"]


def z_threshold() -> float:
    """The ``z`` up to which a model agrees when the config sets none (``verdicts.z_threshold``)."""
    return float(verdicts_default("z_threshold"))


@dataclasses.dataclass(frozen=True)
class Verdict:
    """The verdict on one observable of one case; sigmas and differences in the observable's units."""

    observable: str
    difference_rms: float
    difference_max: float
    terms: dict[str, float]      # RMS over time of each one-sigma term (NaN: not measured)
    sigma: float                 # RMS over time of the combined one-sigma
    z: float
    signal: float
    signal_sigma: float
    verdict: str
    largest_term: str
    note: str

    def as_row(self) -> dict:
        row = {"observable": self.observable, "difference_rms": self.difference_rms,
               "difference_max": self.difference_max}
        row.update({f"sigma_{name}": value for name, value in self.terms.items()})
        row.update({"sigma": self.sigma, "z": self.z, "signal": self.signal, "signal_sigma": self.signal_sigma,
                    "verdict": self.verdict, "largest_term": self.largest_term, "note": self.note})
        return row



def judge(observable: str, difference: Sequence[float], terms: Mapping[str, Sequence[float] | float],
          signal: float, signal_sigma: float, threshold: float | None = None,
          required: Sequence[str] = ()) -> Verdict:
    """The verdict on one observable (module docstring).

    Parameters
    ----------
    observable : str
        Name of the observable (``y_com_L``, ``v_avg``, ...).
    difference : array (T,)
        ``q_model - q_DEM`` at the DEM times.
    terms : mapping name -> array (T,) or scalar
        One-sigma budget terms at the same times; a NaN (or all-NaN) term is one that was
        not measured: it is reported as such and left out of the combined sigma.
    signal, signal_sigma : float
        The DEM signal and its one-sigma; ``signal <= threshold * signal_sigma`` gives
        ``inconclusive``.
        ``signal_sigma`` NaN: not measured (the check is not made, and the note says so).
    threshold : float, optional
        ``z`` up to which the model agrees (default: :func:`z_threshold`, the config schema's).
    required : sequence of str
        Terms without which no verdict is given (``inconclusive``): the reference's own
        uncertainty, without which a "deviates" could be the reference's noise.
    """
    threshold = z_threshold() if threshold is None else threshold
    d = np.asarray(difference, dtype=float)
    if d.ndim != 1 or d.size == 0 or not np.all(np.isfinite(d)):
        raise ValueError(f"{observable}: the difference must be a non-empty finite 1D array")
    sq = np.zeros_like(d)
    rms_terms, known, notes = {}, [], []
    for name, value in terms.items():
        s = np.broadcast_to(np.asarray(value, dtype=float), d.shape)
        if np.any(s < 0):
            raise ValueError(f"{observable}: budget term {name} is negative")
        if not np.any(np.isfinite(s)):
            rms_terms[name] = float("nan")
            notes.append(f"{name} not measured")
            continue
        s = np.where(np.isfinite(s), s, 0.0)
        sq += s ** 2
        rms_terms[name] = rms(s)
        known.append(name)
    sigma = np.sqrt(sq)
    largest = max(known, key=lambda k: rms_terms[k]) if known else ""
    diff_rms, diff_max = rms(d), float(np.max(np.abs(d)))
    if not math.isfinite(signal_sigma):
        notes.append("DEM signal uncertainty not measured")
    if math.isfinite(signal_sigma) and not abs(signal) > threshold * signal_sigma:
        verdict, z = INCONCLUSIVE, float("nan")
        notes.insert(0, f"DEM signal {abs(signal):.3g} not above its uncertainty ({threshold:g} x {signal_sigma:.3g})")
    elif any(name not in known for name in required):
        verdict, z = INCONCLUSIVE, float("nan")
        missing = ", ".join(name for name in required if name not in known)
        notes.insert(0, f"no verdict without {missing}")
    elif not known or not rms(sigma) > 0:
        verdict, z = INCONCLUSIVE, float("nan")
        notes.insert(0, "no uncertainty measured")
    else:
        z = diff_rms / rms(sigma)
        verdict = AGREES if z <= threshold else DEVIATES
    return Verdict(observable, diff_rms, diff_max, rms_terms, rms(sigma), z, float(signal), float(signal_sigma),
                   verdict, largest, "; ".join(notes))


def dem_standard_error(dem_ts: pd.DataFrame, column: str) -> np.ndarray:
    """Standard error of the DEM seed mean of ``column`` per time: ``<column>_sd / sqrt(n_seeds)``.

    All NaN when fewer than two seeds ran (no seed spread measured).
    """
    n = dem_ts["n_seeds"].to_numpy(dtype=float) if "n_seeds" in dem_ts else np.ones(len(dem_ts))
    if f"{column}_sd" not in dem_ts or not np.any(n >= 2):
        return np.full(len(dem_ts), np.nan)
    sd = dem_ts[f"{column}_sd"].to_numpy(dtype=float)
    return np.where(n >= 2, sd / np.sqrt(np.maximum(n, 1)), np.nan)


def dem_signal(values: np.ndarray, standard_error: np.ndarray, change: bool) -> tuple[float, float]:
    """The DEM signal of an observable and its one-sigma.

    ``change``: the RMS over time of ``q(t) - q(0)`` (a drifting observable such as ``y_com``),
    against the RMS of ``sqrt(se(t)^2 + se(0)^2)``; otherwise the RMS of ``q`` itself against
    the RMS of its standard error (a level such as ``v_avg``). NaN sigma: not measured.
    """
    q = np.asarray(values, dtype=float)
    se = np.asarray(standard_error, dtype=float)
    if not np.any(np.isfinite(se)):
        return (rms(q - q[0]) if change else rms(q)), float("nan")
    if change:
        return rms(q - q[0]), rms(np.hypot(se, se[0]))
    return rms(q), rms(se)


def compared_observables(model_ts: pd.DataFrame, dem_ts: pd.DataFrame) -> list[str]:
    """The observables a verdict is given on: every ``y_com_<sp>`` and ``v_avg``, ``phi_avg``,
    ``h`` that both tables hold."""
    return [c for c in model_ts.columns
            if (c.startswith("y_com_") or c in ("v_avg", "phi_avg", "h")) and not c.endswith("_sd") and c in dem_ts]


def case_verdicts(case: str, model_ts_at: pd.DataFrame, dem_ts: pd.DataFrame,
                  model_band_at: pd.DataFrame | None = None,
                  systematic: Mapping[str, float] | None = None,
                  observables: Sequence[str] | None = None, threshold: float | None = None) -> pd.DataFrame:
    """Verdicts on every compared observable of one case, one row each.

    Parameters
    ----------
    case : str
        Case name (first column of the table).
    model_ts_at : DataFrame
        The model's timeseries at the DEM times (``analysis.compare.model_at_dem``).
    dem_ts : DataFrame
        The DEM timeseries (seed means, ``<col>_sd``, ``n_seeds``).
    model_band_at : DataFrame, optional
        The model's one-sigma calibration band at the same times (same column names).
    systematic : mapping term -> (mapping observable -> float), optional
        Measured one-sigma systematics per observable in the observable's units, one budget
        term each (:func:`small_scale_systematics`); a term or observable not given is "not
        measured".
    observables : sequence of str, optional
        Default: every ``y_com_<sp>`` and ``v_avg``, ``phi_avg``, ``h`` both tables hold.
    threshold : float, optional
        ``z`` up to which the model agrees (:func:`judge`; default the config schema's).
    """
    times = model_ts_at["t"].round(9)
    dem = dem_ts.set_index(dem_ts["t"].round(9)).loc[times].reset_index(drop=True)
    band = None
    if model_band_at is not None:
        band = model_band_at.set_index(model_band_at["t"].round(9)).loc[times].reset_index(drop=True)
    if observables is None:
        observables = compared_observables(model_ts_at, dem)
    systematic = systematic if systematic is not None else {}
    rows = []
    for obs in observables:
        d = model_ts_at[obs].to_numpy(dtype=float) - dem[obs].to_numpy(dtype=float)
        se = dem_standard_error(dem, obs)
        terms = {"dem_seeds": se,
                 "calibration": band[obs].to_numpy(dtype=float) if band is not None and obs in band else np.nan,
                 **{term: float(values.get(obs, np.nan)) for term, values in systematic.items()}}
        signal, signal_sigma = dem_signal(dem[obs].to_numpy(dtype=float), se, change=obs.startswith("y_com_"))
        verdict = judge(obs, d, terms, signal, signal_sigma, threshold, required=("dem_seeds",))
        n_seeds = int(dem["n_seeds"].max()) if "n_seeds" in dem else 1
        row = {"case": case, "n_seeds": n_seeds, **verdict.as_row()}
        if n_seeds < 2:
            row["note"] = "; ".join(filter(None, [f"one DEM seed: no seed spread", row["note"]]))
        rows.append(row)
    return pd.DataFrame(rows)


def profile_verdicts(case: str, model_prof_at: pd.DataFrame, dem_prof: pd.DataFrame, dem_ts: pd.DataFrame,
                     band_prof_at: pd.DataFrame | None = None, t: float | None = None,
                     threshold: float | None = None) -> pd.DataFrame:
    """Verdicts on the concentration profiles ``f_i(y)`` at one DEM profile time (default the
    last: the steady profiles of a run long enough to reach them), one row per species.

    The difference is taken over the bins inside the DEM layer (``0 < y < h``, h of the DEM at
    that time) with the model at the same bins (:func:`analysis.compare.model_at_dem`); the
    budget is the DEM seed standard error per bin (``f_<sp>_sd / sqrt(n_seeds)``) and, given
    ``band_prof_at`` (the model's one-sigma calibration band at the same bins, ``t, y,
    f_<sp>``), the calibration term per bin; the small-scale terms are measured on the
    timeseries only and are left out here. The signal is the RMS change of ``f_i`` since
    ``t = 0``. Observable names are ``f_<sp>(y) at t=<t>``.
    """
    times = np.sort(dem_prof["t"].unique())
    t = float(times[-1] if t is None else times[np.argmin(np.abs(times - t))])
    dem_t = dem_prof[np.isclose(dem_prof["t"], t)].sort_values("y")
    dem_0 = dem_prof[np.isclose(dem_prof["t"], times[0])].set_index("y")
    mod_t = model_prof_at[np.isclose(model_prof_at["t"], t)].set_index("y")
    band_t = (band_prof_at[np.isclose(band_prof_at["t"], t)].set_index("y")
              if band_prof_at is not None else pd.DataFrame())
    h = float(np.interp(t, dem_ts["t"], dem_ts["h"]))
    dem_t = dem_t[(dem_t["y"] > 0) & (dem_t["y"] < h) & dem_t["y"].isin(mod_t.index)]
    n = dem_t["n_seeds"].to_numpy(dtype=float) if "n_seeds" in dem_t else np.ones(len(dem_t))
    rows = []
    for sp in [c[2:] for c in dem_prof.columns if c.startswith("f_") and not c.endswith("_sd")]:
        if f"f_{sp}" not in mod_t or dem_t.empty:
            continue
        f_dem = dem_t[f"f_{sp}"].to_numpy(dtype=float)
        d = mod_t.loc[dem_t["y"], f"f_{sp}"].to_numpy(dtype=float) - f_dem
        ok = np.isfinite(d)
        if not ok.any():
            continue
        se = (dem_t[f"f_{sp}_sd"].to_numpy(dtype=float) / np.sqrt(n) if f"f_{sp}_sd" in dem_t and n.max() >= 2
              else np.full(len(dem_t), np.nan))
        f0 = dem_0.reindex(dem_t["y"])[f"f_{sp}"].to_numpy(dtype=float)
        se0 = (dem_0.reindex(dem_t["y"])[f"f_{sp}_sd"].to_numpy(dtype=float) / np.sqrt(n)
               if f"f_{sp}_sd" in dem_0 and n.max() >= 2 else np.full(len(dem_t), np.nan))
        signal = rms((f_dem - f0)[ok])
        signal_sigma = rms(np.hypot(se, se0)[ok]) if np.isfinite(se).any() else float("nan")
        calibration = (band_t.reindex(dem_t["y"])[f"f_{sp}"].to_numpy(dtype=float)[ok]
                       if f"f_{sp}" in band_t else np.nan)
        verdict = judge(f"f_{sp}(y) at t={t:g}", d[ok], {"dem_seeds": se[ok], "calibration": calibration},
                        signal, signal_sigma, threshold, required=("dem_seeds",))
        row = {"case": case, "n_seeds": int(n.max()) if n.size else 1, **verdict.as_row()}
        row["note"] = "; ".join(filter(None, [row["note"], f"{int(ok.sum())} bins, 0 < y < h = {h:.3g}"]))
        rows.append(row)
    return pd.DataFrame(rows)


def small_scale_systematics(terms: pd.DataFrame, dem_ts: pd.DataFrame, observables: Sequence[str],
                            family: str = "small_scale",
                            known: Mapping[str, str] | None = None) -> dict[str, dict[str, float]]:
    """The measured systematic budget terms of one case from a study's table.

    ``terms`` is :func:`analysis.accuracy.study.small_scale_terms`' table (or the no-slip check's,
    :func:`analysis.accuracy.study.base_roughness_term_of`, with ``family="base"`` and ``known=
    BASE_TERMS``); ``y_com`` values (d_s) are taken as they are, relative ones times this case's
    own RMS DEM level. Every term of ``known`` (default
    :data:`analysis.accuracy.terms.SMALL_SCALE_TERMS`) is returned (``<family>_<term>``), NaN where
    the study did not measure it, so that the table shows what is missing.
    """
    known = SMALL_SCALE_TERMS if known is None else known
    out = {f"{family}_{term}": {obs: float("nan") for obs in observables} for term in known}
    for _, row in terms.iterrows():
        obs = row["observable"]
        if obs not in observables or not np.isfinite(row["value"]):
            continue
        value = float(row["value"])
        if row["unit"] == "relative":
            value *= rms(dem_ts[obs].to_numpy(dtype=float))
        if row["term"] not in known:
            raise ValueError(f"unknown systematic term {row['term']!r} for {family}; known: {sorted(known)}")
        out[f"{family}_{row['term']}"][obs] = value
    return out


def base_slip_systematics(base_terms: pd.DataFrame, dem_ts: pd.DataFrame, observables: Sequence[str],
                          slip_excess: float, threshold: float) -> tuple[dict[str, dict[str, float]], str]:
    """The no-slip check's base term as one case carries it, and the note saying how.

    ``base_terms`` is :func:`analysis.accuracy.study.base_roughness_term_of`' table (its
    ``slip_excess`` the check's most-slipping run's). A case whose own ``slip_excess`` (its DEM
    velocity next to the base over v_avg, beyond the no-slip model's,
    :func:`analysis.accuracy.terms.slip_excess`) is not
    above ``threshold`` carries 0; one above it the term times its excess over the check's, at
    most 1 (a stated assumption: the effect in proportion to the slip).
    """
    terms = small_scale_systematics(base_terms, dem_ts, observables, family="base", known=BASE_TERMS)
    if not slip_excess > threshold:
        scale = 0.0
        note = f"base slip excess {slip_excess:.3f} of v_avg <= {threshold:g}: no base term"
    else:
        scale = min(1.0, slip_excess / float(base_terms["slip_excess"].iloc[0]))
        note = f"base term x {scale:.2f} (slip excess {slip_excess:.3f} of v_avg)"
    return {name: {obs: scale * v for obs, v in values.items()} for name, values in terms.items()}, note
