"""Calibration uncertainty carried into the model: one-sigma bands of its observables.

The fitted parameters (``mu_s, mu_m, I0`` of mu(I), ``phi_max, beta`` of phi(I), ``a`` of the
pressure ratio, ``c`` of the drag) come with a covariance from their fits (``fit`` block of a
parameter set: per fit ``sd`` and, when recorded, ``correlation``). Fits of different data
sets are taken as independent: the covariance is block diagonal, one block per fit.

Two ways to carry it into an observable ``q`` (a column of ``timeseries.csv``, or of the
profiles at the DEM's bins):

- :func:`linear_band` (:func:`linear_bands` for several tables of the same solves): linear
  sensitivities, one extra solve per parameter,
  ``J_k = (q(p + s_k e_k) - q(p)) / s_k`` (a one-sigma step, so the secant spans the band
  it predicts), ``var q = J C J^T``;
- :func:`ensemble_band`: brute force, the sample sd of ``q`` over parameter sets drawn from
  the normal distribution of mean ``p`` and covariance ``C`` (the check of the former).
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from scene.parameter_sets import FIT_BLOCKS  # the parameter-set format's owner

from .solver import ModelError, run



@dataclasses.dataclass(frozen=True)
class ParameterCovariance:
    """Mean values and covariance of the fitted parameters, in the order of ``names``."""

    names: tuple[str, ...]
    mean: np.ndarray
    covariance: np.ndarray
    note: str = ""

    @property
    def sd(self) -> np.ndarray:
        return np.sqrt(np.diag(self.covariance))

    def correlation(self) -> np.ndarray:
        sd = self.sd
        return self.covariance / np.outer(sd, sd)


def covariance_from_fit(fit: Mapping, values: Mapping[str, float]) -> ParameterCovariance:
    """The block-diagonal covariance of a parameter set's ``fit`` block.

    Parameters
    ----------
    fit : mapping
        The ``fit`` block: per fit name (:data:`FIT_BLOCKS`) ``sd`` (one-sigma per parameter)
        and optionally ``correlation`` (a matrix in the order of :data:`FIT_BLOCKS`).
    values : mapping
        The parameter values the model runs with (the mean of the distribution).

    Returns
    -------
    ParameterCovariance
        Only the parameters whose fit is recorded; ``note`` names fits without correlations.
    """
    names, sds, blocks, missing = [], [], [], []
    for block, params in FIT_BLOCKS.items():
        entry = fit.get(block)
        if not entry or "sd" not in entry:
            continue
        sd = np.array([float(entry["sd"][p]) for p in params])
        corr = entry.get("correlation")
        if corr is None:
            corr = np.eye(len(params))
            if len(params) > 1:
                missing.append(block)
        corr = np.asarray(corr, dtype=float)
        if corr.shape != (len(params), len(params)) or not np.allclose(corr, corr.T) or \
                np.any(np.abs(np.diag(corr) - 1) > 1e-9):
            raise ValueError(f"fit.{block}.correlation must be a symmetric {len(params)}x{len(params)} "
                             "matrix with unit diagonal")
        names.extend(params)
        sds.append(sd)
        blocks.append(corr * np.outer(sd, sd))
    cov = np.zeros((len(names), len(names)))
    k = 0
    for b in blocks:
        n = b.shape[0]
        cov[k:k + n, k:k + n] = b
        k += n
    note = f"correlations not recorded for {', '.join(missing)}: taken as uncorrelated" if missing else ""
    return ParameterCovariance(tuple(names), np.array([float(values[p]) for p in names]), cov, note)


def _with_values(scene, values: Mapping[str, float]):
    return scene.with_changes(model={**scene.model, **{k: float(v) for k, v in values.items()}})


def model_timeseries(scene, t_eval: np.ndarray, **run_kwargs) -> pd.DataFrame:
    """The model's ``timeseries.csv`` table of ``scene`` at the times ``t_eval``."""
    return run(scene, t_eval=t_eval, **run_kwargs).timeseries()


def linear_bands(scene, cov: ParameterCovariance, solve: Callable[..., Mapping[str, pd.DataFrame]],
                 keys: Mapping[str, Sequence[str]], **run_kwargs) -> dict[str, pd.DataFrame]:
    """One-sigma bands of several tables from the same solves, by linear sensitivities.

    Parameters
    ----------
    scene : scene.Scene
        The case, with the parameter values of ``cov.mean``.
    cov : ParameterCovariance
        The fitted parameters' covariance.
    solve : callable
        ``solve(scene, **run_kwargs) -> {name: DataFrame}``: the tables of one model run, each
        with the same rows for every parameter set (e.g. the timeseries at fixed times and the
        profiles at the DEM's bins).
    keys : mapping
        Per table name, the columns that identify a row (``("t",)``, ``("t", "y")``); every
        other column gets a band.

    Returns
    -------
    dict of DataFrame
        Per table its key columns and the one-sigma of every other column;
        ``attrs["sensitivity"]`` holds the Jacobian per parameter (DataFrame per name) and
        ``attrs["steps"]`` the step used (a step that leaves the steady-flow window is taken to
        the other side).
    """
    base = solve(scene, **run_kwargs)
    columns = {name: [c for c in table.columns if c not in keys[name]] for name, table in base.items()}
    jac = {name: {} for name in base}
    steps = {}
    for param, mean, sd in zip(cov.names, cov.mean, cov.sd):
        if sd == 0:
            for name, table in base.items():
                jac[name][param] = np.zeros((len(table), len(columns[name])))
            steps[param] = 0.0
            continue
        for step in (sd, -sd):
            try:
                moved = solve(_with_values(scene, {param: mean + step}), **run_kwargs)
            except ModelError:
                continue
            break
        else:
            raise ModelError(f"{scene.name}: the model runs neither at {param} + 1 sigma nor at - 1 sigma")
        for name, table in base.items():
            cols = columns[name]
            jac[name][param] = (moved[name][cols].to_numpy(dtype=float) - table[cols].to_numpy(dtype=float)) / step
        steps[param] = float(step)
    out = {}
    for name, table in base.items():
        cols = columns[name]
        if cov.names:
            J = np.stack([jac[name][p] for p in cov.names], axis=-1)      # (rows, columns, parameters)
            var = np.einsum("tcp,pq,tcq->tc", J, cov.covariance, J)
        else:
            var = np.zeros((len(table), len(cols)))
        band = pd.DataFrame(np.sqrt(np.clip(var, 0, None)), columns=cols)
        for k, key in enumerate(keys[name]):
            band.insert(k, key, table[key].to_numpy())
        band.attrs["sensitivity"] = {p: pd.DataFrame(jac[name][p], columns=cols) for p in cov.names}
        band.attrs["steps"] = steps
        out[name] = band
    return out


def linear_band(scene, cov: ParameterCovariance, t_eval: np.ndarray,
                solve: Callable[..., pd.DataFrame] = model_timeseries, **run_kwargs) -> pd.DataFrame:
    """One-sigma band of every timeseries column by linear sensitivities (module docstring);
    :func:`linear_bands` for one table, ``solve(scene, t_eval, **run_kwargs) -> DataFrame``
    (default: the model's timeseries)."""
    return linear_bands(scene, cov, lambda sc, **kw: {"timeseries": solve(sc, t_eval, **kw)},
                        {"timeseries": ("t",)}, **run_kwargs)["timeseries"]


def ensemble_band(scene, cov: ParameterCovariance, t_eval: np.ndarray, members: int, seed: int = 0,
                  solve: Callable[..., pd.DataFrame] = model_timeseries, **run_kwargs) -> pd.DataFrame:
    """One-sigma band of every timeseries column as the sd over an ensemble drawn from ``cov``.

    Members that leave the steady-flow window are redrawn (recorded in ``attrs["redrawn"]``).
    """
    rng = np.random.default_rng(seed)
    samples, redrawn = [], 0
    while len(samples) < members:
        draw = rng.multivariate_normal(cov.mean, cov.covariance)
        try:
            samples.append(solve(_with_values(scene, dict(zip(cov.names, draw))), t_eval, **run_kwargs))
        except ModelError:
            redrawn += 1
            if redrawn > 10 * members:
                raise
    columns = [c for c in samples[0].columns if c != "t"]
    stack = np.stack([s[columns].to_numpy() for s in samples])
    out = pd.DataFrame(stack.std(axis=0, ddof=1), columns=columns)
    out.insert(0, "t", samples[0]["t"].to_numpy())
    out.attrs["redrawn"] = redrawn
    return out


def fitted_covariance(scene, fit: Mapping) -> ParameterCovariance:
    """:func:`covariance_from_fit` at the values ``scene`` runs with, leaving out parameters the
    scene overrides by hand (they are not uncertain in its own terms)."""
    cov = covariance_from_fit(fit, scene.params)
    keep = [i for i, n in enumerate(cov.names) if n not in scene.parameters.overridden]
    return ParameterCovariance(tuple(cov.names[i] for i in keep), cov.mean[keep],
                               cov.covariance[np.ix_(keep, keep)], cov.note)

