"""Injected model errors that prove the verdicts can fail (a mutation table).

The matched model of a case is rerun with a known error (:data:`MUTATIONS`: the segregation
drag ``c`` scaled by 1.3 and by 1/1.3, ``mu_s`` moved by +3 sigma of its fit) and judged
against the same DEM as the unperturbed rerun (:func:`flip_table`): which verdicts flipped to
``deviates``, and for those that did not, why (the observable does not respond to the change,
or the power is too low). :func:`null_agreement` is the other half of the proof: the
unperturbed model against synthetic DEM made from itself plus resampled seed noise agrees
(does not deviate) in about ``1 - alpha`` of the draws.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from . import statistic
from .rules import COUPLED, DEVIATES, VERDICT_ROW

#: name -> (parameter, how, amount): ``scale`` multiplies the value, ``sd`` adds amount x its fit's sd
MUTATIONS = {
    "segregation drag x 1.3": ("c", "scale", 1.3),
    "segregation drag / 1.3": ("c", "scale", 1 / 1.3),
    "mu_s + 3 sd": ("mu_s", "sd", 3.0),
}


def mutated_values(values: Mapping[str, float], fit_sd: Mapping[str, float]) -> dict[str, dict[str, float]]:
    """Per mutation the parameter values that change (:data:`MUTATIONS`); a shift by a fit's sd
    where the set records none is left out."""
    out = {}
    for name, (param, how, amount) in MUTATIONS.items():
        if how == "scale":
            out[name] = {param: float(values[param]) * amount}
        elif param in fit_sd and np.isfinite(fit_sd[param]):
            out[name] = {param: float(values[param]) + amount * float(fit_sd[param])}
    return out


def fit_sds(fit: Mapping) -> dict[str, float]:
    """Every fitted parameter's one-sigma from a parameter set's ``fit`` block."""
    return {p: float(v) for block in fit.values() if isinstance(block, Mapping)
            for p, v in (block.get("sd") or {}).items()}


def flip_table(unperturbed: pd.DataFrame, perturbed: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Which verdicts each mutation flipped, one row per mutation and observable.

    ``unperturbed`` and each of ``perturbed`` are verdict tables of the same case, judged model and
    DEM (:func:`analysis.verdicts.case.judge_case`); only verdict rows are compared. Columns:
    ``case, model`` (the judged model: coupled from t = 0, or restarted from the DEM state),
    ``perturbation, observable, verdict_before, verdict_after, flipped`` (to deviates),
    ``E_before, E_after, change`` (of E), ``u_val, detectable`` (of the perturbed comparison) and
    ``why`` (``flipped``; ``already deviates``; ``does not respond`` where the change is below
    u_val; ``power too low`` where it is below the detectable error; the verdict otherwise).
    """
    before = unperturbed[unperturbed["kind"] == VERDICT_ROW].set_index("observable")
    rows = []
    for name, table in perturbed.items():
        after = table[table["kind"] == VERDICT_ROW].set_index("observable")
        for obs in before.index.intersection(after.index, sort=False):
            b, a = before.loc[obs], after.loc[obs]
            change = float(a["E"] - b["E"])
            flipped = b["verdict"] != DEVIATES and a["verdict"] == DEVIATES
            if flipped:
                why = "flipped"
            elif b["verdict"] == DEVIATES:
                why = "already deviates"
            elif not np.isfinite(a["u_val"]):
                why = f"{a['verdict']}: one seed"
            elif abs(change) < a["u_val"]:
                why = f"does not respond (change {abs(change):.3g} < u_val {a['u_val']:.3g})"
            elif abs(change) < a["detectable"]:
                why = f"power too low (change {abs(change):.3g} < detectable {a['detectable']:.3g})"
            else:
                why = f"{a['verdict']} (change {abs(change):.3g})"
            rows.append({"case": b["case"], "model": b.get("model", COUPLED), "perturbation": name, "observable": obs,
                         "verdict_before": b["verdict"], "verdict_after": a["verdict"], "flipped": bool(flipped),
                         "E_before": float(b["E"]), "E_after": float(a["E"]), "change": change,
                         "u_val": float(a["u_val"]), "detectable": float(a["detectable"]), "why": why})
    return pd.DataFrame(rows)


def null_agreement(model: np.ndarray, seeds: np.ndarray, *, alpha: float, u_input: float = 0.0,
                   u_num: float = 0.0, draws: int = 2000, rng: np.random.Generator | None = None) -> float:
    """Share of synthetic DEM seed sets, the model itself plus resampled seed noise, on which the
    model does not deviate (the verdict's t test, :func:`analysis.verdicts.statistic.significant`).

    ``model`` (T,) and the measured ``seeds`` (n, T) of one observable. Each synthetic seed is the
    model plus ``sum_j z_j (D_j - mean D) / sqrt(n - 1)``, ``z_j`` standard normal: noise of the
    measured seed covariance (persistent offsets and correlation in time included; a Gaussian
    resampling, since drawing among 2 or 3 measured deviations would repeat them).
    """
    rng = np.random.default_rng(0) if rng is None else rng
    x = np.asarray(seeds, dtype=float)
    n = x.shape[0]
    deviations = (x - x.mean(axis=0)) / np.sqrt(n - 1)
    z = rng.standard_normal((draws, n, n))          # draw, synthetic seed, measured deviation
    synthetic = np.asarray(model, dtype=float)[None, None, :] + z @ deviations
    summaries = (np.asarray(model, dtype=float)[None, None, :] - synthetic).mean(axis=-1)
    return float(1 - statistic.significant(summaries, u_input, u_num, alpha=alpha).mean())
