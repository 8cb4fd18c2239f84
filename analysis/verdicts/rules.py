"""Verdicts: the validation comparison of each observable, a test that can fail, with its power.

Each compared observable ``q`` (``y_com`` of a species, ``v_avg``, ``phi_avg``, ``h`` over the
run; each species' ``f_i(y)`` at the last profile time) is judged after ASME V&V 20
(:mod:`analysis.verdicts.statistic`):

- every DEM seed's whole curve is reduced to one number against the model, its summary: for a
  time series the time mean of model minus seed (the mean of its time-block means); for a
  profile the model-minus-seed difference projected on the model's own change of ``f_i`` since
  ``t = 0`` (a mean over the bins would be about zero whatever the model: the inventory is
  fixed), in RMS units of that change;
- ``E`` the seed mean of the summaries; ``u_val = sqrt(u_D^2 + u_input^2 + u_num^2)``: the seed
  standard error (``n - 1`` degrees of freedom), the calibration band and the solver's error at
  its grid, the same summary of each (the band's time mean bounds the band of the time mean);
  nothing else (:data:`STATISTICAL_TERMS`). Differences of set-up between the DEM and the model
  are rows of their own (:mod:`analysis.verdicts.setup`);
- ``t = E / u_val``, the interval ``E +- k u_val`` for the model error and the detectable error
  ``X`` (the smallest detected with ``power`` at the level ``alpha``; config
  ``verdicts.significance`` and ``verdicts.power``, :func:`significance`, :func:`power`).

The verdict: **inconclusive** with one seed (the DEM's own uncertainty is not measured: figure
only); **set-up limited** where a resolved set-up effect the DEM cannot be freed of applies to
the observable (the effect beside it: it never reads "agrees"); **deviates** where
``|t| > k``; **inconclusive** where ``X`` is larger than half the DEM signal (``y_com``,
``f_i``: their RMS change since ``t = 0``; ``v_avg``, ``phi_avg``, ``h``: their RMS level);
else **agrees within +-X**.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from analysis.compare import rms
from scene import read_yaml

from . import statistic
from .setup import SetupEffect, limiting

AGREES, DEVIATES, INCONCLUSIVE, SETUP_LIMITED = "agrees", "deviates", "inconclusive", "set-up limited"
#: the ``model`` column of a verdict row: the coupled model from the scene's start, the same
#: restarted from the DEM's state (``dem.restart_model_at``), or the species transport driven by
#: the DEM's own flow (:mod:`analysis.verdicts.kinematic`)
COUPLED, RESTARTED, KINEMATIC = "coupled", "restarted from the DEM state", "segregation given the DEM flow"
#: the row kinds of a verdict table: a verdict on an observable, or a set-up effect beside it
VERDICT_ROW, SETUP_ROW = "verdict", "set-up"
#: the only terms of u_val (one-sigma, in the observable's units): DEM seeds, calibration, numerics
STATISTICAL_TERMS = ("u_D", "u_input", "u_num")
#: what a DEM signal must exceed twice over for an "agrees" (the detectable error's bound)
SIGNAL_FRACTION = 0.5
#: the workflow's config schema: its ``verdicts`` section owns the verdicts' settings and defaults
CONFIG_SCHEMA = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


@functools.lru_cache(maxsize=None)
def verdicts_default(key: str) -> Any:
    """Default of the config's ``verdicts.<key>`` (``significance``, ``power``,
    ``slip_limit``), read from the config schema, its one owner."""
    return read_yaml(CONFIG_SCHEMA)["properties"]["verdicts"]["properties"][key]["default"]


def significance() -> float:
    """The level of the two-sided test when the config sets none (``verdicts.significance``)."""
    return float(verdicts_default("significance"))


def power() -> float:
    """The power at which the detectable error is stated (``verdicts.power``)."""
    return float(verdicts_default("power"))


@dataclasses.dataclass(frozen=True)
class Verdict:
    """The verdict on one observable of one case, in the observable's units."""

    observable: str
    comparison: statistic.Comparison | None     # None: one seed
    E: float                                     # the comparison error (also with one seed)
    signal: float
    difference_rms: float                        # RMS over time (bins) of model minus seed mean
    verdict: str
    note: str
    setup: tuple[SetupEffect, ...] = ()          # the resolved set-up effects that limit it
    diagnostics: Mapping[str, float] = dataclasses.field(default_factory=dict)

    def seeds_needed(self) -> float:
        """The seeds that would bring the detectable error to half the DEM signal (the bound of an
        "agrees"), from this comparison's seed spread and model-side terms; NaN without a seed
        spread or where no number of seeds would (the model-side terms alone too large)."""
        c = self.comparison
        if c is None or not abs(self.signal) > 0:
            return float("nan")
        n = statistic.seeds_for_detectable(SIGNAL_FRACTION * abs(self.signal), c.u_D * math.sqrt(c.n_seeds),
                                           alpha=c.alpha, power=c.power,
                                           u_model=math.hypot(np.nan_to_num(c.u_input), np.nan_to_num(c.u_num)))
        return float("nan") if n is None else float(n)

    def as_row(self) -> dict:
        """The row of ``verdicts.csv`` (:data:`VERDICT_COLUMNS`)."""
        c = self.comparison
        nan = float("nan")
        low, high = c.interval if c is not None else (nan, nan)
        detectable = c.detectable if c is not None else nan
        return {"kind": VERDICT_ROW, "n_seeds": c.n_seeds if c is not None else 1, "observable": self.observable,
                "E": self.E, "u_D": c.u_D if c else nan, "u_input": c.u_input if c else nan,
                "u_num": c.u_num if c else nan, "u_val": c.u_val if c else nan, "dof": c.dof if c else nan,
                "t": c.t if c else nan, "p_value": c.p_value if c else nan, "k": c.k if c else nan,
                "interval_low": low, "interval_high": high, "detectable": detectable,
                "detectable_fraction": detectable / abs(self.signal) if self.signal else nan,
                "seeds_needed": self.seeds_needed(), "signal": self.signal, "difference_rms": self.difference_rms,
                "correlation_time": self.diagnostics.get("correlation_time", nan),
                "n_blocks": self.diagnostics.get("n_blocks", nan),
                "seed_offset_share": self.diagnostics.get("seed_offset_share", nan),
                "verdict": self.verdict,
                "setup_term": ", ".join(s.term for s in self.setup),
                "setup_effect": sum(s.effect for s in self.setup) if self.setup else nan,
                "note": self.note}


#: the columns of a verdict row, in order (set-up rows add theirs: analysis.verdicts.setup)
VERDICT_COLUMNS = ("case", "kind", "n_seeds", "observable", "E", "u_D", "u_input", "u_num", "u_val", "dof", "t",
                   "p_value", "k", "interval_low", "interval_high", "detectable", "detectable_fraction",
                   "seeds_needed", "signal", "difference_rms", "correlation_time", "n_blocks", "seed_offset_share",
                   "verdict", "setup_term", "setup_effect", "note")


def judge(observable: str, summaries: Sequence[float], signal: float, *, u_input: float = float("nan"),
          u_num: float = float("nan"), setup: Sequence[SetupEffect] = (), difference_rms: float = float("nan"),
          diagnostics: Mapping[str, float] | None = None, alpha: float | None = None,
          power_: float | None = None) -> Verdict:
    """The verdict on one observable (module docstring).

    Parameters
    ----------
    observable : str
        Name of the observable (``y_com_L``, ``v_avg``, ``f_L(y) at t=400``, ...).
    summaries : sequence of float
        Each DEM seed's summary against the model (one seed: no verdict).
    signal : float
        The DEM signal (RMS change since ``t = 0``, or RMS level).
    u_input, u_num : float
        One-sigma calibration and numerical terms of the summary (NaN: not measured).
    setup : sequence of SetupEffect
        The resolved set-up effects that apply to this observable (:func:`analysis.verdicts.setup.limiting`).
    alpha, power_ : float, optional
        Level and power (default: the config schema's, :func:`significance`, :func:`power`).
    """
    alpha = significance() if alpha is None else float(alpha)
    power_ = power() if power_ is None else float(power_)
    e = np.asarray(summaries, dtype=float)
    if e.ndim != 1 or e.size == 0 or not np.all(np.isfinite(e)):
        raise ValueError(f"{observable}: the seed summaries must be a non-empty finite 1D array")
    notes = []
    if not math.isfinite(u_input):
        notes.append("calibration not measured")
    if not math.isfinite(u_num):
        notes.append("numerical error not measured")
    setup = tuple(setup)
    if e.size < 2:
        return Verdict(observable, None, float(e.mean()), float(signal), difference_rms, INCONCLUSIVE,
                       "; ".join(["one DEM seed: no seed spread, figure only", *notes]), setup, diagnostics or {})
    c = statistic.compare_seeds(e, u_input, u_num, alpha=alpha, power=power_)
    # a term not measured entered as 0; the row shows it as not measured
    c = dataclasses.replace(c, u_input=u_input if math.isfinite(u_input) else float("nan"),
                            u_num=u_num if math.isfinite(u_num) else float("nan"))
    low, high = c.interval
    if setup:
        verdict = SETUP_LIMITED
        # a study's effect in the observable's units; the slip limit's finding says itself
        effects = ", ".join(s.applies if s.status else f"{s.term} {s.effect:+.3g} +- {s.noise:.2g}" for s in setup)
        notes.insert(0, f"resolved set-up effect on model minus DEM: {effects}; by the statistic alone "
                        + (f"deviates (t {c.t:.2f})" if c.significant else f"within +-{c.detectable:.3g}"))
    elif c.significant:
        verdict = DEVIATES
        notes.insert(0, f"model error in [{low:.3g}, {high:.3g}] at {1 - alpha:.0%}")
    elif not c.detectable <= SIGNAL_FRACTION * abs(signal):
        verdict = INCONCLUSIVE
        notes.insert(0, f"could miss an error of {c.detectable:.3g}, more than {SIGNAL_FRACTION:g} of the DEM "
                        f"signal {abs(signal):.3g}")
    else:
        verdict = AGREES
        notes.insert(0, f"agrees within +-{c.detectable:.3g} ({c.detectable / abs(signal):.0%} of the signal)")
    return Verdict(observable, c, c.E, float(signal), difference_rms, verdict, "; ".join(notes), setup,
                   diagnostics or {})


def seed_matrix(seed_tables: Sequence[pd.DataFrame], times: np.ndarray, column: str) -> np.ndarray:
    """``column`` of each seed's table at ``times`` (rows matched on ``t`` to 1e-9), (n, T)."""
    out = []
    for table in seed_tables:
        indexed = table.set_index(table["t"].round(9))[column]
        out.append(indexed.reindex(np.round(times, 9)).to_numpy(dtype=float))
    return np.array(out)


def time_series_diagnostics(seeds: np.ndarray, times: np.ndarray) -> dict[str, float]:
    """Correlation time of the DEM signal (:func:`analysis.verdicts.statistic.correlation_time`),
    the number of blocks of three of it in the run, and the share of the seed-to-seed variance
    that persistent offsets make."""
    dt = float(np.median(np.diff(times))) if len(times) > 1 else float("nan")
    tau = statistic.correlation_time(seeds, dt)
    span = float(times[-1] - times[0]) + dt if len(times) > 1 else float("nan")
    blocks = float(math.floor(span / (3 * tau))) if math.isfinite(tau) and tau > 0 else float("nan")
    return {"correlation_time": tau, "n_blocks": blocks,
            "seed_offset_share": statistic.seed_offset_share(seeds, tau, dt)}


def compared_observables(model_ts: pd.DataFrame, dem_ts: pd.DataFrame) -> list[str]:
    """The observables a verdict is given on: every ``y_com_<sp>`` and ``v_avg``, ``phi_avg``,
    ``h`` that both tables hold."""
    return [c for c in model_ts.columns
            if (c.startswith("y_com_") or c in ("v_avg", "phi_avg", "h")) and not c.endswith("_sd") and c in dem_ts]


def _common_times(model_ts_at: pd.DataFrame, seed_tables: Sequence[pd.DataFrame]) -> np.ndarray:
    times = set(np.round(model_ts_at["t"].to_numpy(dtype=float), 9))
    for table in seed_tables:
        times &= set(np.round(table["t"].to_numpy(dtype=float), 9))
    return np.array(sorted(times))


def case_verdicts(case: str, model_ts_at: pd.DataFrame, dem_seed_ts: Sequence[pd.DataFrame],
                  model_band_at: pd.DataFrame | None = None, numerical_at: pd.DataFrame | None = None,
                  setup: Sequence[SetupEffect] = (), observables: Sequence[str] | None = None,
                  alpha: float | None = None, power_: float | None = None) -> pd.DataFrame:
    """Verdicts on every compared time series of one case, one row each (:data:`VERDICT_COLUMNS`).

    Parameters
    ----------
    case : str
        Case name (first column of the table).
    model_ts_at : DataFrame
        The model's timeseries at the DEM times (``analysis.compare.model_at_dem``).
    dem_seed_ts : sequence of DataFrame
        Each DEM seed's timeseries (one table: one seed, no verdict).
    model_band_at, numerical_at : DataFrame, optional
        The model's one-sigma calibration band and its numerical error at the same times (same
        column names); None: not measured.
    setup : sequence of SetupEffect
        This case's set-up effects (:func:`analysis.verdicts.setup.setup_effects`); the
        resolved ones that apply limit their observable's verdict.
    observables : sequence of str, optional
        Default: every ``y_com_<sp>`` and ``v_avg``, ``phi_avg``, ``h`` both tables hold.
    alpha, power_ : float, optional
        Level and power (:func:`judge`; default the config schema's).
    """
    times = _common_times(model_ts_at, dem_seed_ts)
    model = model_ts_at.set_index(model_ts_at["t"].round(9)).loc[times]
    if observables is None:
        observables = compared_observables(model_ts_at, dem_seed_ts[0])
    rows = []
    for obs in observables:
        seeds = seed_matrix(dem_seed_ts, times, obs)
        s = model[obs].to_numpy(dtype=float)
        mean = seeds.mean(axis=0)
        signal = rms(mean - mean[0]) if obs.startswith("y_com_") else rms(mean)
        terms = {}
        for name, table in (("u_input", model_band_at), ("u_num", numerical_at)):
            if table is not None and obs in table:
                at = table.set_index(table["t"].round(9))[obs].reindex(times).to_numpy(dtype=float)
                terms[name] = float(np.mean(np.abs(at)))     # bounds the term of the time mean
        verdict = judge(obs, statistic.seed_summaries(s, seeds), signal, setup=limiting(setup, obs),
                        difference_rms=rms(s - mean), diagnostics=time_series_diagnostics(seeds, times),
                        alpha=alpha, power_=power_, **terms)
        rows.append({"case": case, **verdict.as_row()})
    return pd.DataFrame(rows, columns=list(VERDICT_COLUMNS))


def profile_shape(model_t: np.ndarray, model_0: np.ndarray | None, dem_change: np.ndarray) -> np.ndarray:
    """The unit vector a profile's differences are projected on: the model's change of ``f_i``
    since ``t = 0`` at the judged bins (the DEM seed mean's change where the model's is not
    given or zero; uniform where both are zero)."""
    for w in (None if model_0 is None else model_t - model_0, dem_change):
        if w is not None and np.all(np.isfinite(w)) and np.linalg.norm(w) > 1e-9:
            return w / np.linalg.norm(w)
    return np.full(model_t.size, 1 / math.sqrt(model_t.size))


def profile_verdicts(case: str, model_prof_at: pd.DataFrame, dem_seed_prof: Sequence[pd.DataFrame],
                     dem_ts: pd.DataFrame, band_prof_at: pd.DataFrame | None = None,
                     numerical_prof_at: pd.DataFrame | None = None, t: float | None = None,
                     setup: Sequence[SetupEffect] = (), alpha: float | None = None,
                     power_: float | None = None) -> pd.DataFrame:
    """Verdicts on the concentration profiles ``f_i(y)`` at one DEM profile time (default the
    last), one row per species, observable ``f_<sp>(y) at t=<t>``.

    The bins inside the DEM layer (``0 < y < h``, ``h`` of the DEM seed mean ``dem_ts`` at that
    time) that every seed and the model hold; each seed's summary is its model-minus-seed
    difference projected on :func:`profile_shape` over ``sqrt(bins)`` (an over-segregation by a
    fraction ``a`` of the model's change reads ``a`` times its RMS); ``u_input``, ``u_num`` the
    same projection's bound from the band (``sum |u_y| s_y / sqrt(bins)``). The signal is the RMS
    change of the DEM seed mean's ``f_i`` since ``t = 0``.
    """
    times = np.sort(dem_seed_prof[0]["t"].unique())
    t = float(times[-1] if t is None else times[np.argmin(np.abs(times - t))])
    t0 = float(times[0])
    h = float(np.interp(t, dem_ts["t"], dem_ts["h"]))

    def at(table, when, column, ys):
        """``column`` of ``table`` at time ``when`` and bins ``ys`` (None: no such column)."""
        block = table[np.isclose(table["t"], when)]
        if column not in block:
            return None
        return block.set_index(block["y"].round(9))[column].reindex(np.round(ys, 9)).to_numpy(dtype=float)

    ys = np.sort(dem_seed_prof[0].loc[np.isclose(dem_seed_prof[0]["t"], t), "y"].to_numpy(dtype=float))
    ys = ys[(ys > 0) & (ys < h)]
    rows = []
    for sp in [c[2:] for c in dem_seed_prof[0].columns if c.startswith("f_") and not c.endswith("_sd")]:
        model_t = at(model_prof_at, t, f"f_{sp}", ys)
        if model_t is None:
            continue
        seeds = np.array([at(p, t, f"f_{sp}", ys) for p in dem_seed_prof])
        seeds_0 = np.array([at(p, t0, f"f_{sp}", ys) for p in dem_seed_prof])
        ok = np.isfinite(model_t) & np.all(np.isfinite(seeds), axis=0) & np.all(np.isfinite(seeds_0), axis=0)
        if not ok.any():
            continue
        model_0 = at(model_prof_at, t0, f"f_{sp}", ys)
        mean, mean_0 = seeds[:, ok].mean(axis=0), seeds_0[:, ok].mean(axis=0)
        shape = profile_shape(model_t[ok], None if model_0 is None else model_0[ok], mean - mean_0)
        summaries = (model_t[ok][None, :] - seeds[:, ok]) @ shape / math.sqrt(ok.sum())
        terms = {}
        for name, table in (("u_input", band_prof_at), ("u_num", numerical_prof_at)):
            values = at(table, t, f"f_{sp}", ys) if table is not None else None
            if values is not None:
                terms[name] = float(np.abs(shape) @ np.abs(values[ok]) / math.sqrt(ok.sum()))
        name = f"f_{sp}(y) at t={t:g}"
        verdict = judge(name, summaries, rms(mean - mean_0), setup=limiting(setup, name),
                        difference_rms=rms(model_t[ok] - mean), alpha=alpha, power_=power_, **terms)
        row = {"case": case, **verdict.as_row()}
        row["note"] = "; ".join(filter(None, [row["note"], f"{int(ok.sum())} bins, 0 < y < h = {h:.3g}"]))
        rows.append(row)
    return pd.DataFrame(rows, columns=list(VERDICT_COLUMNS))
