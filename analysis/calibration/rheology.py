"""The fits of the model constants to the workbench's own DEM (docs/model.md, Parameters).

From the steady bulk states of monodisperse chutes at several angles (and plane-shear cells,
fitted together with them), each a point of :mod:`analysis.calibration.bulk`:

- ``mu = tau/P`` and ``I = gammadot d / sqrt(P/rho_p)`` fitted to ``mu_s + (mu_m - mu_s)/(1 + I0/I)``;
- ``phi`` against ``I`` fitted to ``phi_max - beta I``;
- ``a`` from ``P/sigma_yy = 1 - a tan(theta)`` (the model's P is the mean pressure);

and from a binary mixture, the drag coefficient ``c`` by matching the model's ``y_com(t)`` to
the DEM's (:func:`fit_scalar` with a misfit the caller builds, :mod:`analysis.calibration.drag`),
and optionally the composition-dependent ``phi_max(f)`` (:func:`fit_phi_composition`). Units:
the model's (lengths d_s, stress rho_p g d_s, rho_p = 1).

A calibration with fewer steady angles than asked raises
:class:`~analysis.calibration.bulk.CalibrationError`; nothing is written then. Fits use
``scipy.optimize.curve_fit``; uncertainties are one standard deviation from its covariance
(scaled by the residuals).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from scipy.optimize import curve_fit, minimize_scalar

from continuum.closures import mu_of_I, phi_max_of_composition, phi_of_I
from scene.parameter_sets import FIT_BLOCKS, parameter_set_document

from .bulk import CalibrationError, plain_json, read_bulk


@dataclasses.dataclass(frozen=True)
class Fit:
    """Fitted values with one-sigma uncertainties, the rms residual and the number of points."""

    values: dict[str, float]
    sd: dict[str, float]
    rms_residual: float
    n_points: int
    # correlation matrix of the parameters in the order of ``values`` (None for one parameter);
    # mu_m and I0 are strongly correlated, which a band from the sd alone would overstate
    correlation: list[list[float]] | None = None
    # weighted fits: chi-square per degree of freedom (about 1 when the form and the errors hold)
    reduced_chi2: float | None = None

    def as_dict(self) -> dict:
        out = {"values": self.values, "sd": self.sd, "rms_residual": self.rms_residual, "n_points": self.n_points}
        if self.correlation is not None:
            out["correlation"] = self.correlation
        if self.reduced_chi2 is not None:
            out["reduced_chi2"] = self.reduced_chi2
        return out


POINT_COLUMNS = ("source", "case", "I", "I_se", "mu", "mu_se", "phi", "phi_se")


def case_points(cases: Sequence[tuple[Mapping, pd.DataFrame]], source: str) -> pd.DataFrame:
    """The steady cases as fit points (one row a case, :func:`case_point`): ``source, case, I,
    I_se, mu, mu_se, phi, phi_se``.

    ``source`` labels where they come from (``chute``, ``shear``, ``mixture``); ``case`` is
    the case's ``case`` (or ``scene``, or its angle) entry. A steady case without a point
    with finite standard errors is refused (:class:`CalibrationError`, naming it): its
    weight in the fit would be a guess.
    """
    rows = []
    for s, _ in cases:
        if s["state"] != "steady":
            continue
        label = s.get("case") or s.get("scene") or (f"{s['theta']:g} deg" if s.get("theta") is not None else "")
        point = s.get("point")
        if not point:
            raise CalibrationError(f"case {label}: no case point in its bulk summary (binned by an older "
                                   "analysis: bin it again)")
        se = [point.get(k, float("nan")) for k in ("I_se", "mu_se", "phi_se")]
        if not all(np.isfinite(se)) or min(se) <= 0:
            raise CalibrationError(f"case {label}: standard errors {se} of I, mu, phi are not finite and "
                                   f"positive ({point.get('n_blocks')} time block(s)): no weight for the fit")
        rows.append({"source": source, "case": str(label), **{k: float(point[k]) for k in POINT_COLUMNS[2:]}})
    return pd.DataFrame(rows, columns=list(POINT_COLUMNS))


#: edges (in I) of the ranges over which the residuals of the joint fit are summarised
RESIDUAL_EDGES = (1e-4, 3e-3, 1e-2, 3e-2, 0.1, 0.2, 0.3, 0.45, 0.7, 1.0, 10.0)


def residuals_by_I(points: pd.DataFrame, fit_mu: Fit, fit_phi: Fit, edges: Sequence[float] = RESIDUAL_EDGES) -> list[dict]:
    """Mean residuals (data - fit) of mu and phi per range of I and source, with their standard errors.

    The points are :func:`case_points`; a range's standard error combines its points' own
    (mu's with I's carried through the curve's slope). A range whose mean mu residual is more
    than twice its standard error and 0.02 away from zero is where the fitted form misses the
    data (``misfit: true``).
    """
    mu_p, phi_p = [fit_mu.values[k] for k in FIT_BLOCKS["mu_of_I"]], [fit_phi.values[k] for k in FIT_BLOCKS["phi_of_I"]]
    I, I_se = points["I"].to_numpy(float), points["I_se"].to_numpy(float)
    r_mu = points["mu"].to_numpy(float) - mu_of_I(I, *mu_p)
    r_phi = points["phi"].to_numpy(float) - _phi_law(I, *phi_p)
    se_mu = _effective_sigma(mu_of_I, I, mu_p, points["mu_se"].to_numpy(float), I_se)
    se_phi = _effective_sigma(_phi_law, I, phi_p, points["phi_se"].to_numpy(float), I_se)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        for source in sorted(points["source"].unique()):
            sel = ((points["I"] >= lo) & (points["I"] < hi) & (points["source"] == source)).to_numpy()
            n = int(sel.sum())
            if n == 0:
                continue
            mean_mu, err_mu = float(np.mean(r_mu[sel])), float(np.sqrt(np.sum(se_mu[sel] ** 2)) / n)
            out.append({"I_low": lo, "I_high": hi, "source": source, "n": n, "mu_residual": mean_mu,
                        "mu_residual_se": err_mu, "phi_residual": float(np.mean(r_phi[sel])),
                        "phi_residual_se": float(np.sqrt(np.sum(se_phi[sel] ** 2)) / n),
                        "misfit": bool(abs(mean_mu) > max(2 * err_mu, 0.02))})
    return out


def calibrate_rheology(cases: Sequence[tuple[Mapping, pd.DataFrame]], min_steady: int,
                       shear_cases: Sequence[tuple[Mapping, pd.DataFrame]] = (), mu_I_max: float | None = None) -> dict:
    """Fit mu(I), phi(I) and a from the monodisperse cases, one point per steady case.

    ``cases``: ``(summary, profiles)`` of :func:`analyse_calibration_run` (the chutes);
    ``shear_cases``: the same of :func:`analysis.calibration.shear.analyse_shear_run` (plane shear at
    imposed pressure). Each steady case is one point (:func:`case_points`: its bulk means with
    standard errors from time blocks), weighted by those errors, I's carried through the
    curve's slope; the covariance is scaled by the reduced chi-square where that exceeds 1
    (the scatter then says the errors are too small or the form misses: ``reduced_chi2``).
    With shear cases, mu(I) and phi(I) are fitted to the chute and shear
    points together (``a`` needs an inclination: chutes only), the chutes' own fit is kept
    under ``chutes_only``, the cells' own under ``shear_only`` and the joint fit's residuals
    per range of I under ``residuals_by_I``. Returns the fits (:meth:`Fit.as_dict`, with their correlation
    matrices), the angles used and rejected (with their state), and the data points. Raises
    :class:`CalibrationError` with fewer than ``min_steady`` steady angles.

    ``mu_I_max``: fit mu(I) to the points at I <= this only (the form saturates, the DEM's mu
    keeps rising at large I); phi(I) and the residuals of ``residuals_by_I`` cover every point,
    so the ranges left out show how far the curve misses there. None: every point.
    """
    summaries = [c[0] for c in cases]
    check_angles(summaries, min_steady)
    used = [(s, p) for s, p in cases if s["state"] == "steady"]
    chute = case_points(used, "chute")
    shear = case_points(shear_cases, "shear")
    points = pd.concat([chute, shear], ignore_index=True) if len(shear) else chute
    I, mu, phi = (points[k].to_numpy(float) for k in ("I", "mu", "phi"))
    I_se, mu_se, phi_se = (points[k].to_numpy(float) for k in ("I_se", "mu_se", "phi_se"))
    in_range = I <= mu_I_max if mu_I_max is not None else np.ones(I.size, bool)
    fit_mu = fit_mu_of_I(I[in_range], mu[in_range], mu_se[in_range], I_se[in_range])
    weak = check_conditioning(fit_mu, [s["theta"] for s, _ in used])
    fit_phi = fit_phi_of_I(I, phi, phi_se, I_se)
    tan = np.array([s["tan_theta"] for s, _ in used])
    ratio = np.array([s["P_over_sigma_yy"] for s, _ in used])
    ratio_se = np.array([s["P_over_sigma_yy_sd"] / math.sqrt(max(s["n_bulk_bins"], 1)) for s, _ in used])
    fit_a = fit_pressure_ratio(tan, ratio, sigma=np.maximum(ratio_se, 1e-6))
    return {
        "mu_of_I": fit_mu.as_dict(), "phi_of_I": fit_phi.as_dict(), "pressure_ratio": fit_a.as_dict(),
        "weakly_determined": {k: f"{fit_mu.values[k]:.3g} +- {fit_mu.sd[k]:.2g}: the steady points reach I <= "
                                 f"{float(np.nanmax(I)):.2g} only, short of the saturation of mu(I); the fitted curve "
                                 "holds in the fitted range of I" for k in weak},
        "I_range": [float(np.nanmin(I)), float(np.nanmax(I))],
        "angles_used": [s["theta"] for s, _ in used],
        "angles_rejected": {f"{s['theta']:g}": s["state"] for s in summaries if s["state"] != "steady"},
        "per_angle": [{k: s[k] for k in s if k not in ("seed_states",)} for s in summaries],
        "momentum_check": {f"{s['theta']:g}": {"tau_over_sigma_yy": s["tau_over_sigma_yy"],
                                                "tan_theta": s["tan_theta"]} for s, _ in used},
        "mu_I_max": mu_I_max,
        "mu_I_range": [float(np.nanmin(I[in_range])), float(np.nanmax(I[in_range]))],
    } | (_joint_block(chute, shear, shear_cases, fit_mu, fit_phi, points) if len(shear) else {})


def _joint_block(chute, shear, shear_cases, fit_mu: Fit, fit_phi: Fit, points) -> dict:
    """What a joint chute + shear fit adds to :func:`calibrate_rheology`'s result."""
    def own_fits(p) -> dict:
        """mu(I) and phi(I) of one source's points alone (or why they cannot be fitted)."""
        try:
            return {"mu_of_I": fit_mu_of_I(p["I"], p["mu"], p["mu_se"], p["I_se"]).as_dict(),
                    "phi_of_I": fit_phi_of_I(p["I"], p["phi"], p["phi_se"], p["I_se"]).as_dict(),
                    "I_range": [float(p["I"].min()), float(p["I"].max())]}
        except (CalibrationError, RuntimeError, ValueError) as exc:      # too few points alone
            return {"error": str(exc)}

    # the chutes alone, and the cells alone (the homogeneous, local rheology without the chutes' layers)
    chutes_only, shear_only = own_fits(chute), own_fits(shear)
    keep = ("case", "state", "mu", "I", "I_sd", "phi", "P_over_sigma_yy", "target_I", "pressure", "velocity", "wall",
            "linearity", "wall_state", "mu_wall_change", "gap_state", "gap_change", "v_avg_change", "n_bulk_bins",
            "seeds", "species", "point")
    return {
        "sources": {"chute": int(len(chute)), "shear": int(len(shear))},
        "chutes_only": chutes_only,
        "shear_only": shear_only,
        "shear": {
            "cases_used": sorted(str(c) for c in shear["case"].unique()),
            "cases_rejected": {str(s.get("case", s.get("scene"))): s["state"] for s, _ in shear_cases
                               if s["state"] != "steady"},
            "I_range": [float(shear["I"].min()), float(shear["I"].max())],
            "per_case": [{k: s[k] for k in keep if k in s} for s, _ in shear_cases],
        },
        "residuals_by_I": residuals_by_I(points, fit_mu, fit_phi),
        "points": points.to_dict(orient="records"),
    }


# ----------------------------------------------------------------------------------------
# fits
# ----------------------------------------------------------------------------------------
def _fit(model, x, y, p0, names, bounds=(-np.inf, np.inf), sigma=None, x_sd=None) -> Fit:
    """Least squares of ``model(x, *p)`` to ``y``.

    Without ``sigma``: unweighted, the covariance scaled by the residuals. With ``sigma`` (the
    points' one-sigma): weighted, ``x_sd`` (the x's one-sigma) carried through the model's
    slope (effective variance, iterated), the covariance the absolute one scaled by the
    reduced chi-square where that exceeds 1 (``Fit.reduced_chi2``).
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size <= len(p0):
        raise CalibrationError(f"{x.size} data points cannot fit {len(p0)} parameters ({', '.join(names)})")
    chi2 = None
    if sigma is None:
        popt, pcov = curve_fit(model, x, y, p0=p0, bounds=bounds, absolute_sigma=False, maxfev=20000)
    else:
        sigma = np.asarray(sigma, float)
        effective = sigma
        for _ in range(3):
            popt, pcov = curve_fit(model, x, y, p0=p0, bounds=bounds, sigma=effective, absolute_sigma=True,
                                   maxfev=20000)
            if x_sd is None:
                break
            effective, p0 = _effective_sigma(model, x, popt, sigma, x_sd), list(popt)
        chi2 = float(np.sum(((y - model(x, *popt)) / effective) ** 2) / (x.size - len(p0)))
        pcov = pcov * max(1.0, chi2)
    resid = y - model(x, *popt)
    sd = np.sqrt(np.clip(np.diag(pcov), 0, np.inf))
    correlation = None
    if len(names) > 1 and np.all(sd > 0) and np.all(np.isfinite(pcov)):
        correlation = [[float(v) for v in row] for row in pcov / np.outer(sd, sd)]
    return Fit({n: float(v) for n, v in zip(names, popt)}, {n: float(s) for n, s in zip(names, sd)},
               float(np.sqrt(np.mean(resid ** 2))), int(x.size), correlation, chi2)


def _effective_sigma(model, x, params, sigma, x_sd) -> np.ndarray:
    """One-sigma of ``y`` with that of ``x`` carried through the model's slope (central difference)."""
    x = np.asarray(x, float)
    dx = 1e-6 * np.maximum(np.abs(x), 1e-12)
    slope = (model(x + dx, *params) - model(x - dx, *params)) / (2 * dx)
    return np.hypot(np.asarray(sigma, float), slope * np.asarray(x_sd, float))


def _phi_law(I, phi_max, beta):
    """The dilatancy law as the fit sees it: :func:`continuum.closures.phi_of_I` unbounded."""
    return phi_of_I(I, phi_max, beta)


def fit_mu_of_I(I, mu, mu_sd=None, I_sd=None, p0=(0.35, 0.6, 0.3)) -> Fit:
    """Fit ``mu_s, mu_m, I0`` of ``mu(I) = mu_s + (mu_m - mu_s)/(1 + I0/I)`` (weighted with
    ``mu_sd``, ``I_sd`` where given: :func:`_fit`)."""
    return _fit(mu_of_I, I, mu, list(p0), FIT_BLOCKS["mu_of_I"],
                bounds=([0.0, 0.0, 1e-4], [2.0, 3.0, 10.0]), sigma=mu_sd, x_sd=I_sd)


def fit_phi_of_I(I, phi, phi_sd=None, I_sd=None) -> Fit:
    """Fit ``phi_max, beta`` of ``phi = phi_max - beta I`` (weighted as :func:`fit_mu_of_I`)."""
    return _fit(_phi_law, I, phi, [0.6, 0.2], FIT_BLOCKS["phi_of_I"], sigma=phi_sd, x_sd=I_sd)


def fit_pressure_ratio(tan_theta, ratio, sigma=None) -> Fit:
    """Fit ``a`` of ``P/sigma_yy = 1 - a tan(theta)``."""
    return _fit(lambda x, a: 1.0 - a * x, tan_theta, ratio, [0.0], FIT_BLOCKS["pressure_ratio"], sigma=sigma)


def fit_scalar(misfit: Callable[[float], float], bounds: tuple[float, float], n_points: int,
               name: str = "c", xtol: float = 1e-3) -> Fit:
    """Minimise a sum-of-squares misfit over one parameter (bounded Brent).

    ``misfit(x)`` returns the sum of squared residuals of ``n_points`` data. The uncertainty
    is the Gauss-Newton one: ``sd^2 = 2 s^2 / misfit''(x*)``, ``s^2 = misfit(x*)/(n - 1)``.
    """
    res = minimize_scalar(misfit, bounds=bounds, method="bounded", options={"xatol": xtol})
    x, f0 = float(res.x), float(res.fun)
    step = max(1e-3, 0.05 * abs(x))
    lo, hi = max(bounds[0], x - step), min(bounds[1], x + step)
    f_lo, f_hi = misfit(lo), misfit(hi)
    # second derivative from the three points (uneven spacing near a bound)
    curv = 2.0 * ((f_hi - f0) / (hi - x) - (f0 - f_lo) / (x - lo)) / (hi - lo) if hi > x > lo else float("nan")
    s2 = f0 / max(n_points - 1, 1)
    sd = math.sqrt(2.0 * s2 / curv) if curv > 0 else float("inf")
    return Fit({name: x}, {name: sd}, math.sqrt(f0 / max(n_points, 1)), int(n_points))


def ycom_sse(dem_t, dem_ycom: np.ndarray, model_t, model_ycom: np.ndarray) -> tuple[float, int]:
    """Sum of squared differences of ``y_com_i(t) - y_com_i(0)`` (model interpolated to the DEM's times).

    The displacement since the start is compared, so that a small offset of the initial
    states (settled DEM packing vs the model's uniform mixture) does not bias the rate.
    """
    dem_ycom, model_ycom = np.atleast_2d(dem_ycom), np.atleast_2d(model_ycom)
    sse, n = 0.0, 0
    for d_col, m_col in zip(dem_ycom, model_ycom):
        m = np.interp(dem_t, model_t, m_col)
        r = (d_col - d_col[0]) - (m - m[0])
        sse += float(np.sum(r ** 2))
        n += r.size
    return sse, n


def fit_phi_composition(phi, I, f, diameters, phi_max: float, beta: float) -> Fit:
    """Fit ``chi`` of the composition-dependent packing ``phi = phi_max(f) - beta I``.

    ``phi_max(f) = phi_max + chi sum_{d_i > d_j} f_i f_j (1 - d_j/d_i)``
    (:func:`continuum.closures.phi_max_of_composition`), with ``phi_max`` and ``beta`` from
    the monodisperse fit; ``f`` has shape (N, n_points).
    """
    f = np.asarray(f, float)
    x = np.arange(f.shape[1])
    target = np.asarray(phi, float) + beta * np.asarray(I, float)

    def model(idx, chi):
        return phi_max_of_composition(f[:, idx.astype(int)], diameters, phi_max, chi)

    return _fit(model, x, target, [0.0], ("chi_phi",))


# ----------------------------------------------------------------------------------------
# the parameter set
# ----------------------------------------------------------------------------------------
def parameter_set(name: str, fitted: Mapping[str, float], base: Mapping[str, float], provenance: str,
                  fit: Mapping) -> dict:
    """A calibrated parameter set (:mod:`scene.parameter_sets`) with a ``fit`` block.

    ``base`` supplies what is not fitted (``b`` and the Yennemadi constants, as the paper
    gives them); ``fit`` records scenes, seeds, angles used and rejected, residuals and
    uncertainties.
    """
    values = {k: float(v) for k, v in base.items()}
    values.update({k: float(v) for k, v in fitted.items()})
    return parameter_set_document(name, values, provenance, calibrated=True, fit=plain_json(fit))


def check_conditioning(fit: Fit, angles: Sequence[float], required: Sequence[str] = ("mu_s",)) -> list[str]:
    """Raise :class:`CalibrationError` when a ``required`` value is not determined by the data
    (its uncertainty exceeds its magnitude, e.g. mu_s when the steady angles span only the
    nearly linear part of mu(I)). Returns the other values that are not determined (reported
    as weakly determined: with steady angles short of the saturation of mu(I), mu_m and I0 are
    known only through the slope (mu_m - mu_s)/I0 in the fitted range)."""
    weak = [k for k, v in fit.values.items() if not fit.sd[k] < abs(v)]
    bad = [k for k in weak if k in required]
    if bad:
        detail = ", ".join(f"{k} = {fit.values[k]:.3g} +- {fit.sd[k]:.2g}" for k in bad)
        raise CalibrationError(f"the steady angles {list(angles)} do not determine {detail}: no parameter set written")
    return [k for k in weak if k not in required]


def check_angles(summaries: Sequence[Mapping], min_steady: int) -> None:
    """Raise :class:`CalibrationError` unless at least ``min_steady`` angles are steady."""
    steady = [s for s in summaries if s["state"] == "steady"]
    if len(steady) < min_steady:
        states = ", ".join(f"{s['theta']:g} deg {s['state']}" for s in summaries)
        raise CalibrationError(f"only {len(steady)} steady angle(s), {min_steady} needed ({states}): "
                               "no parameter set written")


def rheology_from_files(case_dirs: Sequence[str | Path], min_steady: int, out_json: str | Path,
                        failure_report: str | Path, shear_dirs: Sequence[str | Path] = (),
                        mu_I_max: float | None = None) -> dict:
    """Fit the rheology from calibration cases on disk and write ``out_json``.

    ``shear_dirs``: plane-shear cases (``bulk.json`` and ``profiles.csv`` as the chutes'),
    fitted together with the chutes (:func:`calibrate_rheology`). When the DEM does not
    support the fit, nothing is written to ``out_json``; the reason goes to
    ``failure_report`` (and :class:`CalibrationError` is raised).
    """
    Path(failure_report).unlink(missing_ok=True)
    try:
        result = calibrate_rheology([read_bulk(d) for d in case_dirs], min_steady,
                                    [read_bulk(d) for d in shear_dirs], mu_I_max)
    except CalibrationError as exc:
        Path(failure_report).parent.mkdir(parents=True, exist_ok=True)
        Path(failure_report).write_text(f"Calibration NOT written: {exc}\ncases: {', '.join(map(str, case_dirs))}\n")
        raise
    result["cases"] = [str(d) for d in case_dirs]
    if shear_dirs:
        result["shear"]["dirs"] = [str(d) for d in shear_dirs]
    Path(out_json).parent.mkdir(parents=True, exist_ok=True)
    Path(out_json).write_text(json.dumps(plain_json(result), indent=1))
    return result
