"""Set-up differences between the DEM and the model: findings beside the verdicts, not sigma.

The DEM scale study (a larger base, the paper's depth, no start-up shear) measures how the
model-minus-DEM difference changes when the DEM's set-up moves towards the model's (every run
with its matched model): each such change is a *set-up effect*
(``small_scale_box``, ``small_scale_depth``, ``small_scale_start_shear``), a row of
kind ``set-up`` in the verdict table with its signed effect (observable units: the study's
relative values times the case's RMS DEM level), its own seed noise and whether it is resolved:
``|effect| > z_{1 - alpha/2} noise`` with at least :data:`MIN_SEEDS` DEM seeds on each side.

The study runs on each reference scene of ``accuracy.dem_scale.scenes``. An effect measured on
one case applies to that case (its DEM, the small variant, cannot be freed of it), whatever the
other references measured; it is carried to a case that is no reference only once at least two
references agree with each other within noise (:func:`carry`). A resolved effect that applies
makes its observable's verdict ``set-up limited`` (:mod:`analysis.verdicts.rules`).

The slip limit (:func:`slip_limit_effects`): every case's own DEM is checked for slip at its
base (:func:`analysis.accuracy.terms.slip_excess`: the first bin's velocity over the surface
velocity, beyond the no-slip model's). Above ``verdicts.slip_limit`` the flow observables
(:data:`SLIP_OBSERVABLES`) get the set-up finding ``base_slip_limit`` instead of a verdict; the
segregation observables are judged as before.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from analysis.accuracy.terms import SMALL_SCALE_TERMS

#: DEM seeds on each side of a set-up change before its effect may be called resolved
MIN_SEEDS = 3
MEASURED, CARRIED, NOT_CARRIED, FREE, NOT_MEASURED = ("measured on this case", "carried", "not carried",
                                                      "free of it", "not measured")
#: the slip limit's term, and the observables a slipping base changes: the flow's speed and depth
SLIP_TERM = "base_slip_limit"
SLIP_OBSERVABLES = ("v_avg", "h")
OVER_LIMIT, WITHIN_LIMIT = "over the limit", "within the limit"


@dataclasses.dataclass(frozen=True)
class SetupEffect:
    """One set-up effect on one observable of one case (observable units)."""

    term: str
    observable: str
    effect: float          # signed change of model minus DEM when the DEM is freed of it; NaN: none
    noise: float           # its one-sigma seed noise
    seeds: int             # the fewer DEM seeds of its two sides
    resolved: bool
    applies: str           # MEASURED, CARRIED, NOT_CARRIED, FREE or NOT_MEASURED (with a reason)
    note: str = ""
    status: str = ""       # the row's verdict column where not resolved/not resolved (the slip limit's)

    @property
    def limits(self) -> bool:
        """Resolved and applying to the case: its observable's verdict is set-up limited."""
        return self.resolved and self.applies.startswith((MEASURED, CARRIED))

    def as_row(self, case: str) -> dict:
        """A ``set-up`` row of ``verdicts.csv`` (:data:`SETUP_COLUMNS` beside the verdict columns)."""
        if self.status:
            status = self.status
        elif self.applies.startswith(NOT_CARRIED):
            status = NOT_CARRIED
        elif not math.isfinite(self.effect):
            status = NOT_MEASURED
        else:
            status = "resolved" if self.resolved else "not resolved"
        return {"case": case, "kind": "set-up", "observable": self.observable, "verdict": status,
                "setup_term": self.term, "setup_effect": self.effect, "setup_noise": self.noise,
                "setup_seeds": self.seeds, "setup_resolved": self.resolved, "setup_applies": self.applies,
                "note": self.note}


#: the columns only set-up rows fill
SETUP_COLUMNS = ("setup_noise", "setup_seeds", "setup_resolved", "setup_applies")


def is_resolved(effect: float, noise: float, seeds: int, alpha: float) -> bool:
    """``|effect| > z_{1 - alpha/2} noise`` with at least :data:`MIN_SEEDS` seeds per side."""
    return bool(seeds >= MIN_SEEDS and math.isfinite(effect) and math.isfinite(noise)
                and abs(effect) > stats.norm.ppf(1 - alpha / 2) * noise)


def _finite(measured: Mapping[str, tuple]) -> dict[str, tuple]:
    """The measured scenes whose effect and noise (the first two values) are both finite."""
    return {c: v for c, v in measured.items() if math.isfinite(v[0]) and math.isfinite(v[1])}


def carry(measured: Mapping[str, tuple[float, float]], case: str, alpha: float) -> tuple[float, float, str]:
    """The effect a case takes from scenes measured: ``(effect, noise, how)``.

    Its own measurement where it has one; else the mean over the measured scenes once at least
    two of them agree pairwise within ``z_{1 - alpha/2}`` times their combined noise; else NaN,
    saying why (``measured`` maps a measured case to its ``(effect, noise)``).
    """
    if case in measured:
        effect, noise = measured[case]
        return effect, noise, MEASURED
    finite = _finite(measured)
    if len(finite) < 2:
        names = ", ".join(sorted(measured)) or "no scene"
        return float("nan"), float("nan"), f"{NOT_CARRIED}: measured on {names} only (a second scene must agree)"
    z = stats.norm.ppf(1 - alpha / 2)
    for (a, (ea, na)), (b, (eb, nb)) in itertools.combinations(finite.items(), 2):
        if abs(ea - eb) > z * math.hypot(na, nb):
            return float("nan"), float("nan"), f"{NOT_CARRIED}: {a} and {b} disagree ({ea:.3g} against {eb:.3g})"
    effects = np.array([v[0] for v in finite.values()])
    noises = np.array([v[1] for v in finite.values()])
    return (float(effects.mean()), float(np.sqrt(np.sum(noises ** 2)) / len(noises)),
            f"{CARRIED} from {', '.join(sorted(finite))} (agreeing within noise)")


def _study_rows(table: pd.DataFrame, term: str, obs: str, level: float) -> tuple[float, float, int, str]:
    """A study table's signed effect, noise and seeds of ``term`` on ``obs`` in the case's units."""
    hit = table[(table["term"] == term) & (table["observable"] == obs)] if len(table) else table
    if not len(hit):
        return float("nan"), float("nan"), 0, ""
    row = hit.iloc[0]
    scale = level if row.get("unit") == "relative" else 1.0
    note = str(row["note"]) if isinstance(row.get("note"), str) else ""
    if "effect" in row and pd.notna(row.get("effect")):
        effect = float(row["effect"])
    else:       # a table of before the signed effect: its RMS, sign unknown
        effect = float(row["value"])
        note = "; ".join(filter(None, [note, "sign not recorded (RMS of the change)"]))
    seeds = int(min(row.get("seeds_variant", 1), row.get("seeds_baseline", 1)))
    return effect * scale, float(row["noise"]) * scale, seeds, note


def read_scale_terms(files: Sequence[str | os.PathLike], cases: Sequence[str]) -> dict[str, pd.DataFrame]:
    """The scale studies' tables a case's verdicts read: ``{case measured on: table}``.

    ``files`` and ``cases`` in the same order (the workflow's ``scale`` input and ``scale_case``
    parameter).
    """
    files, cases = list(files), list(cases)
    if len(files) != len(cases):
        raise ValueError(f"{len(files)} scale study table(s) for {len(cases)} case(s) measured on: {cases}")
    return {c: pd.read_csv(f) for c, f in zip(cases, files)}


def setup_effects(case: str, observables: Sequence[str], dem_level: Mapping[str, float], *,
                  scale_terms: Mapping[str, pd.DataFrame] | None = None,
                  alpha: float = 0.05) -> list[SetupEffect]:
    """The set-up effects of one case, every term and observable (module doc).

    Parameters
    ----------
    case, observables
        The case and its time-series observables.
    dem_level : mapping observable -> float
        The case's RMS DEM level (relative study values are multiplied by it).
    scale_terms : mapping case -> DataFrame
        The DEM scale studies' tables (:func:`analysis.accuracy.study.small_scale_terms`) by the
        reference case each was measured on (:func:`read_scale_terms`): the case's own where it
        is one of them (its effects, whatever the others measured), else every reference's
        (:func:`carry`). None: not measured.
    alpha
        The level (resolution and agreement between scenes at ``z_{1 - alpha/2}``).
    """
    out = []
    if scale_terms is None:       # the study did not run: no rows (the page says which ran)
        return out
    for term in SMALL_SCALE_TERMS:
        name = f"small_scale_{term}"
        for obs in observables:
            level = dem_level.get(obs, float("nan"))
            rows = {ref: _study_rows(table, term, obs, level) for ref, table in scale_terms.items()}
            effect, noise, how = carry({ref: row[:2] for ref, row in rows.items()}, case, alpha)
            if case in rows:
                _, _, seeds, note = rows[case]
            else:       # the seeds and notes of the references carried from (else of every one)
                used = _finite(rows) if how.startswith(CARRIED) else rows
                seeds = min((row[2] for row in used.values()), default=0)
                note = "; ".join(f"{ref}: {row[3]}" for ref, row in used.items() if row[3])
            out.append(SetupEffect(name, obs, effect, noise, seeds, is_resolved(effect, noise, seeds, alpha),
                                   how, note))
    return out


def slip_limit_effects(observables: Sequence[str], slip: float, slip_noise: float, seeds: int,
                       slip_limit: float) -> list[SetupEffect]:
    """The slip limit's rows: one per flow observable (:data:`SLIP_OBSERVABLES`) of the case.

    Parameters
    ----------
    observables
        The case's time-series observables.
    slip, slip_noise
        The case's slip excess (:func:`analysis.accuracy.terms.slip_excess` of its seed mean, a
        fraction of the surface velocity) and its seed standard error (NaN with one seed).
    seeds
        The DEM seeds it was measured on.
    slip_limit
        ``verdicts.slip_limit``: above it the flow observables are set-up limited (the row is
        resolved and applies), whatever the statistic says; a NaN slip (not measured) limits nothing.
    """
    over = bool(slip > slip_limit)
    how = (f"{MEASURED}: its DEM's base slips {slip:.3f} of the surface velocity > {slip_limit:g}" if over else
           f"{FREE}: slip {slip:.3f} <= {slip_limit:g}" if math.isfinite(slip) else f"{NOT_MEASURED}: no slip measured")
    note = "setup_effect: the slip excess, a fraction of the surface velocity (not the observable's units)"
    return [SetupEffect(SLIP_TERM, obs, slip, slip_noise, seeds, over, how, note,
                        status=OVER_LIMIT if over else WITHIN_LIMIT if math.isfinite(slip) else NOT_MEASURED)
            for obs in observables if obs in SLIP_OBSERVABLES]


def limiting(effects: Sequence[SetupEffect], observable: str) -> tuple[SetupEffect, ...]:
    """The effects that make ``observable``'s verdict set-up limited (:attr:`SetupEffect.limits`)."""
    return tuple(e for e in effects if e.observable == observable and e.limits)
