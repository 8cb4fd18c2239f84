"""The validation comparison of one observable, after ASME V&V 20, from per-seed summaries.

Comparison error ``E = S - D``: the model ``S`` minus the DEM ``D``, each DEM seed's whole curve
reduced to one number against the model (:func:`seed_summaries`: the time mean of its
model-minus-seed difference, i.e. the mean of its time-block means), ``E`` the mean over seeds.
Validation uncertainty ``u_val = sqrt(u_num^2 + u_input^2 + u_D^2)``:

- ``u_D``: the DEM seed uncertainty, the standard error of the seed mean of the summaries
  (``n - 1`` degrees of freedom: seed-to-seed differences are mostly persistent offsets over a
  run, so a seed is one sample however many frames it has);
- ``u_input``: the calibration band (the fitted parameters' covariance carried through the
  model), taken as known (infinite degrees of freedom);
- ``u_num``: the solver's error at its grid, known likewise.

Nothing else enters ``u_val``: differences of set-up between the DEM and the model are findings
reported beside the verdict (:mod:`analysis.verdicts.setup`), not uncertainties.

``t = E / u_val`` follows a t distribution of ``dof`` degrees of freedom (Welch-Satterthwaite,
``dof = u_val^4 / (u_D^4 / (n - 1))``, which is ``n - 1`` when ``u_D`` is the only term; ``u_D``
enters it at its upper-quartile bound, :data:`UD_QUANTILE`, which keeps the false-alarm rate at
the level with 3 seeds whatever the share of ``u_input``); the
model error lies in ``E +- k u_val``, ``k = t_{1 - alpha/2, dof}``. The smallest model error the
comparison detects with probability ``power`` at level ``alpha`` (:func:`detectable_error`) is
``lambda u_val`` with ``lambda`` the noncentrality at which the two-sided t test's noncentral-t
power reaches ``power``; :func:`seeds_for_detectable` inverts it for the seeds a stated error
needs.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np
from scipy import optimize, stats


@dataclasses.dataclass(frozen=True)
class Comparison:
    """One observable's comparison error, its uncertainty and what the test can detect
    (units of the observable)."""

    E: float
    u_D: float
    u_input: float
    u_num: float
    u_val: float
    dof: float
    t: float
    p_value: float
    k: float                 # coverage factor t_{1 - alpha/2, dof}: the interval is E +- k u_val
    detectable: float        # smallest |model error| detected with the stated power at the level
    n_seeds: int
    alpha: float
    power: float

    @property
    def interval(self) -> tuple[float, float]:
        """Where the model error lies at level ``alpha``: ``E -+ k u_val``."""
        return self.E - self.k * self.u_val, self.E + self.k * self.u_val

    @property
    def significant(self) -> bool:
        """``|t| > k``: the model error is not zero at level ``alpha``."""
        return bool(abs(self.t) > self.k)


#: the quantile of chi^2_{n-1} at which u_D enters the degrees of freedom (module doc): plain
#: Welch-Satterthwaite plugs in the estimated u_D and flags 7.8 % instead of 5 % at 3 seeds when
#: u_input is a third of u_D (a small u_D by chance raises the dof); at the upper-quartile bound
#: of u_D the rate stays within 3.8-5.1 % at 3 seeds and 4.4-5.1 % at 5 over all ratios
UD_QUANTILE = 0.25


def welch_satterthwaite(u_D: float | np.ndarray, n_seeds: int, *known: float | np.ndarray) -> float | np.ndarray:
    """Effective degrees of freedom of ``u_val`` when ``u_D`` (``n_seeds - 1`` of them) is
    combined with ``known`` terms (infinite degrees of freedom), Welch-Satterthwaite with ``u_D``
    at its upper bound ``u_D^2 (n - 1) / chi^2_{UD_QUANTILE, n - 1}`` (:data:`UD_QUANTILE`);
    ``n - 1`` without known terms, ``inf`` when ``u_D`` is 0."""
    u_D2 = np.asarray(u_D, dtype=float) ** 2 * (n_seeds - 1) / stats.chi2.ppf(UD_QUANTILE, n_seeds - 1)
    known2 = sum(np.asarray(u, dtype=float) ** 2 for u in known) if known else 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        dof = np.where(u_D2 > 0, (u_D2 + known2) ** 2 / (u_D2 ** 2 / (n_seeds - 1)), np.inf)
    return float(dof) if np.ndim(dof) == 0 else dof


def coverage_factor(dof: float, alpha: float) -> float:
    """``t_{1 - alpha/2, dof}`` (the normal quantile for infinite ``dof``)."""
    return float(stats.norm.ppf(1 - alpha / 2) if not math.isfinite(dof) else stats.t.ppf(1 - alpha / 2, dof))


def power_of(noncentrality: float | np.ndarray, dof: float, alpha: float) -> float | np.ndarray:
    """Probability that the two-sided test at level ``alpha`` flags a model error of
    ``noncentrality`` times ``u_val`` (noncentral t of ``dof`` degrees of freedom)."""
    k = coverage_factor(dof, alpha)
    if not math.isfinite(dof):
        return stats.norm.sf(k - noncentrality) + stats.norm.cdf(-k - noncentrality)
    # the far tail's term is below 1e-6 where scipy's noncentral t returns NaN for it
    return stats.nct.sf(k, dof, noncentrality) + np.nan_to_num(stats.nct.cdf(-k, dof, noncentrality))


def detectable_error(u_val: float, dof: float, alpha: float, power: float) -> float:
    """The smallest model error detected with probability ``power`` at level ``alpha``:
    ``lambda u_val``, ``power_of(lambda) = power`` (module doc)."""
    if not (u_val > 0 and dof > 0):
        return float("nan")
    hi = 1.0
    while power_of(hi, dof, alpha) < power:       # bracket first: the noncentral t is NaN far out
        hi *= 2
    lam = optimize.brentq(lambda x: power_of(x, dof, alpha) - power, 0.0, hi, xtol=1e-10)
    return float(lam * u_val)


def detectable_error_approx(u_val: float, dof: float, alpha: float, power: float) -> float:
    """The textbook approximation of :func:`detectable_error`:
    ``(t_{1 - alpha/2, dof} + t_{power, dof}) u_val`` (one tail of the test ignored)."""
    t_power = stats.norm.ppf(power) if not math.isfinite(dof) else stats.t.ppf(power, dof)
    return float((coverage_factor(dof, alpha) + t_power) * u_val)


def compare_seeds(summaries: Sequence[float], u_input: float = 0.0, u_num: float = 0.0, *,
                  alpha: float, power: float) -> Comparison:
    """The comparison of one observable from its per-seed summaries (module doc).

    Parameters
    ----------
    summaries : sequence of float, at least 2
        Each seed's model-minus-DEM summary (:func:`seed_summaries`).
    u_input, u_num : float
        One-sigma calibration and numerical terms of the same summary (NaN: not measured,
        taken as 0).
    alpha, power : float
        Level of the two-sided test and the power at which the detectable error is stated.
    """
    e = np.asarray(summaries, dtype=float)
    if e.ndim != 1 or e.size < 2 or not np.all(np.isfinite(e)):
        raise ValueError("a comparison needs finite summaries of at least two seeds")
    n = int(e.size)
    u_input = 0.0 if not math.isfinite(u_input) else float(u_input)
    u_num = 0.0 if not math.isfinite(u_num) else float(u_num)
    u_D = float(np.std(e, ddof=1) / math.sqrt(n))
    u_val = math.sqrt(u_D ** 2 + u_input ** 2 + u_num ** 2)
    dof = welch_satterthwaite(u_D, n, u_input, u_num)
    E = float(e.mean())
    k = coverage_factor(dof, alpha)
    if u_val > 0:
        t = E / u_val
        p = float(2 * (stats.norm.sf(abs(t)) if not math.isfinite(dof) else stats.t.sf(abs(t), dof)))
    else:
        t, p = (math.inf if E else 0.0), (0.0 if E else 1.0)
    return Comparison(E=E, u_D=u_D, u_input=u_input, u_num=u_num, u_val=u_val, dof=dof, t=t, p_value=p, k=k,
                      detectable=detectable_error(u_val, dof, alpha, power), n_seeds=n, alpha=alpha, power=power)


def significant(summaries: np.ndarray, u_input: float | np.ndarray = 0.0, u_num: float | np.ndarray = 0.0, *,
                alpha: float) -> np.ndarray:
    """:attr:`Comparison.significant` of many comparisons at once: ``summaries`` (..., n) the
    per-seed summaries of each (the last axis the seeds), the model-side terms broadcast to
    the rest; the same t test as :func:`compare_seeds`, vectorised for synthetic draws."""
    e = np.asarray(summaries, dtype=float)
    n = e.shape[-1]
    u_D = e.std(axis=-1, ddof=1) / np.sqrt(n)
    u_val = np.sqrt(u_D ** 2 + np.asarray(u_input, dtype=float) ** 2 + np.asarray(u_num, dtype=float) ** 2)
    dof = np.broadcast_to(welch_satterthwaite(u_D, n, u_input, u_num), u_D.shape)
    k = np.where(np.isfinite(dof), stats.t.ppf(1 - alpha / 2, np.minimum(dof, 1e12)), stats.norm.ppf(1 - alpha / 2))
    return np.abs(e.mean(axis=-1)) > k * u_val


def seed_summaries(model: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """Each seed's summary: the time mean of ``model - seed`` (``model`` (T,), ``seeds`` (n, T);
    NaN times of a seed left out of its mean)."""
    d = np.asarray(model, dtype=float)[None, :] - np.asarray(seeds, dtype=float)
    return np.nanmean(d, axis=1)


def correlation_time(seeds: np.ndarray, dt: float) -> float:
    """Correlation time of the DEM signal's fluctuations: ``dt (1 + 2 sum_lag rho(lag))``, the
    spacing of effectively independent samples, ``rho`` the autocorrelation of the
    seed-mean-removed residuals about each seed's own mean (pooled over seeds; the sum stops
    at the first lag where ``rho <= 0``). NaN with fewer than two seeds or four times."""
    x = np.asarray(seeds, dtype=float)
    if x.ndim != 2 or x.shape[0] < 2 or x.shape[1] < 4:
        return float("nan")
    r = x - x.mean(axis=0, keepdims=True)          # what the seed mean does not explain
    r = r - r.mean(axis=1, keepdims=True)          # each seed's persistent offset removed
    var = float(np.mean(r ** 2))
    if not var > 0:
        return float("nan")
    g = 1.0
    for lag in range(1, x.shape[1] // 2):
        rho = float(np.mean(r[:, lag:] * r[:, :-lag])) / var
        if rho <= 0:
            break
        g += 2 * rho
    return float(g * dt)


def seed_offset_share(seeds: np.ndarray, correlation: float, dt: float) -> float:
    """Share of the seed-to-seed variance of the per-seed time means that persistent offsets
    make: 1 minus what the fluctuations alone give (their variance times ``correlation / (T dt)``)
    over the measured variance; NaN when not measurable."""
    x = np.asarray(seeds, dtype=float)
    if x.ndim != 2 or x.shape[0] < 2 or not math.isfinite(correlation):
        return float("nan")
    r = x - x.mean(axis=0, keepdims=True)
    means = r.mean(axis=1)
    measured = float(np.var(means, ddof=1))
    # the seed mean removed takes (n - 1) / n of each variance away
    fluct = float(np.mean((r - means[:, None]) ** 2) * x.shape[0] / (x.shape[0] - 1))
    expected = fluct * min(1.0, correlation / (x.shape[1] * dt))
    return float(np.clip(1 - expected / measured, 0, 1)) if measured > 0 else float("nan")


def seeds_for_detectable(error: float, seed_sd: float, *, alpha: float, power: float, u_model: float = 0.0,
                         n_max: int = 10000) -> int | None:
    """The fewest seeds (at least 2) whose comparison detects a model error of ``error`` with
    ``power`` at ``alpha``: the smallest ``n`` with ``detectable_error(u_val(n)) <= error``,
    ``u_val(n)^2 = seed_sd^2 / n + u_model^2``, ``seed_sd`` the measured seed-to-seed sd of the
    summaries, ``u_model`` the model-side terms (calibration, numerics) that seeds do not
    reduce. None when no number of seeds up to ``n_max`` does (``u_model`` alone too large:
    the detectable error never falls below ``z_{1-alpha/2} + z_power`` times it)."""
    if not (error > 0 and seed_sd >= 0 and math.isfinite(seed_sd)):
        return None

    def detects(n: int) -> bool:
        u_D = seed_sd / math.sqrt(n)
        u_val = math.hypot(u_D, u_model)
        return detectable_error(u_val, welch_satterthwaite(u_D, n, u_model), alpha, power) <= error

    if not detects(n_max):
        return None
    low, high = 1, 2           # detects(low) False by convention, find the first True (monotone in n)
    while not detects(high):
        low, high = high, min(2 * high, n_max)
    while high - low > 1:
        mid = (low + high) // 2
        low, high = (low, mid) if detects(mid) else (mid, high)
    return high
