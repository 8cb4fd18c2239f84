"""Set-up differences between the DEM and the model: findings beside the verdicts, not sigma.

The DEM scale study (a larger base, the paper's depth, no start-up shear) and the no-slip check
(a rougher base) measure how the model-minus-DEM difference changes when the DEM's set-up moves
towards the model's (every run with its matched model): each such change is a *set-up effect*
(``small_scale_box``, ``small_scale_depth``, ``small_scale_start_shear``, ``base_slip``), a row of
kind ``set-up`` in the verdict table with its signed effect (observable units: the study's
relative values times the case's RMS DEM level), its own seed noise and whether it is resolved:
``|effect| > z_{1 - alpha/2} noise`` with at least :data:`MIN_SEEDS` DEM seeds on each side.

An effect measured on one case applies to that case (its DEM, the small variant, cannot be
freed of it); it is carried to another only once a second scene agrees with it within noise
(:func:`carry`). A resolved effect that applies makes its observable's verdict ``set-up
limited`` (:mod:`analysis.verdicts.rules`). The base effect applies where the case's DEM slips
beyond ``verdicts.base_slip_threshold``, scaled by that slip excess over the check's (at most 1);
a case below it is free of it.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from analysis.accuracy.terms import BASE_TERMS, SMALL_SCALE_TERMS

#: DEM seeds on each side of a set-up change before its effect may be called resolved
MIN_SEEDS = 3
MEASURED, CARRIED, NOT_CARRIED, FREE, NOT_MEASURED = ("measured on this case", "carried", "not carried",
                                                      "free of it", "not measured")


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

    @property
    def limits(self) -> bool:
        """Resolved and applying to the case: its observable's verdict is set-up limited."""
        return self.resolved and self.applies.startswith((MEASURED, CARRIED))

    def as_row(self, case: str) -> dict:
        """A ``set-up`` row of ``verdicts.csv`` (:data:`SETUP_COLUMNS` beside the verdict columns)."""
        if self.applies.startswith(NOT_CARRIED):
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


def carry(measured: Mapping[str, tuple[float, float]], case: str, alpha: float) -> tuple[float, float, str]:
    """The effect a case takes from scenes measured: ``(effect, noise, how)``.

    Its own measurement where it has one; else the mean over the measured scenes once at least
    two of them agree pairwise within ``z_{1 - alpha/2}`` times their combined noise; else NaN,
    saying why (``measured`` maps a measured case to its ``(effect, noise)``).
    """
    if case in measured:
        effect, noise = measured[case]
        return effect, noise, MEASURED
    finite = {c: v for c, v in measured.items() if math.isfinite(v[0]) and math.isfinite(v[1])}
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


def setup_effects(case: str, observables: Sequence[str], dem_level: Mapping[str, float], *,
                  scale_terms: pd.DataFrame | None = None, scale_case: str | None = None,
                  base_terms: pd.DataFrame | None = None, base_case: str | None = None,
                  slip_excess: float = float("nan"), slip_threshold: float = 0.05,
                  alpha: float = 0.05) -> list[SetupEffect]:
    """The set-up effects of one case, every term and observable (module doc).

    Parameters
    ----------
    case, observables
        The case and its time-series observables.
    dem_level : mapping observable -> float
        The case's RMS DEM level (relative study values are multiplied by it).
    scale_terms, scale_case
        The DEM scale study's table (:func:`analysis.accuracy.study.small_scale_terms`) and the
        case it was measured on; None: not measured.
    base_terms, base_case
        The no-slip check's base table (:func:`analysis.accuracy.study.base_roughness_term_of`)
        and the case it was measured on.
    slip_excess, slip_threshold
        This case's slip excess over the no-slip model and ``verdicts.base_slip_threshold``.
    alpha
        The level (resolution and agreement between scenes at ``z_{1 - alpha/2}``).
    """
    out = []
    families = [("small_scale", SMALL_SCALE_TERMS, scale_terms, scale_case), ("base", BASE_TERMS, base_terms, base_case)]
    for family, known, table, measured_on in families:
        if table is None:       # the study did not run: no rows (the page says which ran)
            continue
        for term in known:
            name = f"{family}_{term}"
            for obs in observables:
                effect, noise, seeds, note = _study_rows(table, term, obs, dem_level.get(obs, float("nan")))
                scale = 1.0
                if family == "base":
                    if not slip_excess > slip_threshold:
                        out.append(SetupEffect(name, obs, effect, noise, seeds, is_resolved(effect, noise, seeds, alpha),
                                               f"{FREE}: slip excess {slip_excess:.3f} of v_avg <= {slip_threshold:g}",
                                               note))
                        continue
                    # in proportion to the slip (a stated assumption), at most the check's own
                    scale = min(1.0, slip_excess / float(table["slip_excess"].iloc[0]))
                effect, noise = effect * scale, noise * scale
                effect, noise, how = carry({measured_on: (effect, noise)} if measured_on else {}, case, alpha)
                if family == "base" and scale < 1:
                    note = "; ".join(filter(None, [note, f"x {scale:.2f} (slip excess {slip_excess:.3f})"]))
                out.append(SetupEffect(name, obs, effect, noise, seeds, is_resolved(effect, noise, seeds, alpha),
                                       how, note))
    return out


def limiting(effects: Sequence[SetupEffect], observable: str) -> tuple[SetupEffect, ...]:
    """The effects that make ``observable``'s verdict set-up limited (:attr:`SetupEffect.limits`)."""
    return tuple(e for e in effects if e.observable == observable and e.limits)
