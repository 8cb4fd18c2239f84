"""Time integration of the 1D model and its output tables.

The semi-discrete system (:mod:`continuum.system`) is integrated by an integration strategy
passed to :func:`run`: by default (:class:`BandedBDF`) scipy's variable-order BDF through
``solve_ivp`` with the banded Jacobian that one batched right-hand side evaluation provides and
a band LU of its Newton matrix (:mod:`continuum.newton`; with the exact dilatancy Jacobian, its
bordered form); :class:`SparseBDF` is scipy's BDF with the same Jacobian and its own sparse LU,
:class:`DenseBDF` the pdepe-style baseline (scipy's BDF with its dense difference Jacobian).
The observables of the tables come from :mod:`scene.observables`, the implementation the DEM
analysis uses too. Outputs: ``timeseries.csv`` (t, h, v_avg, phi_avg, y_com_<species>) and
``profiles.csv`` (t, y, phi, v, f_<species>), the layout the DEM analysis writes too, and
``run.json`` (wall time, steps, conservation error, bounds).
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from scene import bulk_band
from scene import observables
from scene.flow import flow_window_refusal
from scene.solids import solid_depth_at_rest

from . import closures, newton
from .grid import Grid
from .initial import initial_fractions
from .ranges import check_numerical_range
from .system import System, build_system


class ModelError(RuntimeError):
    """The model cannot be run as asked (e.g. outside the steady-flow window)."""


class IntegrationError(RuntimeError):
    """The time integration failed; the message gives the time reached and the reason."""

    def __init__(self, t_reached: float, reason: str):
        self.t_reached, self.reason = t_reached, reason
        super().__init__(f"integration failed at t = {t_reached:.6g}: {reason}")


@dataclasses.dataclass
class Result:
    """Model solution at output times; arrays indexed [time, (species,) cell]."""

    names: list[str]
    diameters: np.ndarray
    t: np.ndarray
    xi: np.ndarray             # cell centres in xi
    widths: np.ndarray         # cell widths in xi
    f: np.ndarray              # (T, N, nc)
    v: np.ndarray              # (T, nc)
    phi: np.ndarray            # (T, nc)
    h: np.ndarray              # (T,)
    stats: dict

    @property
    def y(self) -> np.ndarray:
        return self.h[:, None] * self.xi[None, :]

    @property
    def dy(self) -> np.ndarray:
        """Cell widths in d_s, (T, nc)."""
        return self.h[:, None] * self.widths[None, :]

    def y_com(self) -> np.ndarray:
        """``int y phi f_i dy / int phi f_i dy`` per time and species, (T, N) (:mod:`scene.observables`)."""
        phi_i = self.phi[:, None, :] * self.f
        return observables.y_com_profiles(self.y[:, None, :], phi_i, self.dy[:, None, :])

    def v_avg(self) -> np.ndarray:
        """Mass-weighted depth average of v (:mod:`scene.observables`)."""
        return observables.v_avg_profiles(self.phi, self.v, self.dy)

    def phi_avg(self) -> np.ndarray:
        """Mean phi in the bulk, leaving out :func:`scene.bulk_band` next to base and surface (as the DEM side)."""
        band = np.array([bulk_band(self.diameters, h) for h in self.h])
        return observables.phi_bulk_profiles(self.y, self.phi, self.h, band, self.dy)

    def timeseries(self) -> pd.DataFrame:
        data = {"t": self.t, "h": self.h, "v_avg": self.v_avg(), "phi_avg": self.phi_avg()}
        ycom = self.y_com()
        for i, n in enumerate(self.names):
            data[f"y_com_{n}"] = ycom[:, i]
        return pd.DataFrame(data)

    def profiles(self, times) -> pd.DataFrame:
        """Long table of profiles at the output times nearest to ``times``."""
        rows = []
        for t in times:
            k = int(np.argmin(np.abs(self.t - t)))
            block = {"t": np.full(self.xi.size, self.t[k]), "y": self.y[k], "phi": self.phi[k], "v": self.v[k]}
            for i, n in enumerate(self.names):
                block[f"f_{n}"] = self.f[k, i]
            rows.append(pd.DataFrame(block))
        return pd.concat(rows, ignore_index=True)


def check_flow_window(scene) -> str:
    """Refuse, before integrating, a chute that never flows or (unless asked) accelerates for ever
    (the window and its wording: :func:`scene.flow.flow_window_refusal`)."""
    reason = flow_window_refusal(scene)
    if reason:
        raise ModelError(f"{scene.name}: {reason}")
    return closures.steady_flow_window(scene.theta, scene.params)[0]


def output_times(scene, t0: float = 0.0) -> np.ndarray:
    """The run's output times from ``t0``: every ``timeseries_dt``, the profile times and t_end.

    A grid time within round-off of a profile time or t_end is that time: from a restart at
    t0 = 300 the grid's 300 + 250 x 1.2 came out as 599.9999999999, a second row at t = 600.
    """
    dt = scene.timeseries_dt()
    exact = np.array([t for t in scene.profile_times() if t >= t0] + [scene.t_end], dtype=float)
    grid = t0 + dt * np.arange(int(np.floor((scene.t_end - t0) / dt + 1e-9)) + 1)
    near = np.isclose(grid[:, None], exact[None, :], rtol=0.0, atol=1e-9 * max(1.0, scene.t_end)).any(axis=1)
    return np.union1d(grid[~near], exact)


@dataclasses.dataclass(frozen=True)
class BandedBDF:
    """Integration strategy (the default): scipy's BDF through ``solve_ivp`` with the system's banded
    coloured Jacobian (:class:`continuum.system.ColouredJacobian`; with ``model.numerics.dilatancy_jacobian:
    exact`` its bordered form) and a LAPACK band LU of the Newton matrix (:class:`continuum.newton.BandedBDF`)."""

    name = "BDF, banded coloured Jacobian, band LU"

    def __call__(self, fun, jac, t_span, y0, t_eval, rtol, atol, max_step):
        return solve_ivp(fun, t_span, y0, method=newton.BandedBDF, t_eval=t_eval, jac=jac, rtol=rtol, atol=atol,
                         max_step=max_step)


@dataclasses.dataclass(frozen=True)
class SparseBDF:
    """scipy's BDF untouched: the banded coloured Jacobian (h and P frozen) and scipy's sparse LU (SuperLU)."""

    name = "BDF, banded coloured Jacobian, SuperLU"

    def __call__(self, fun, jac, t_span, y0, t_eval, rtol, atol, max_step):
        return solve_ivp(fun, t_span, y0, method="BDF", t_eval=t_eval, jac=jac, rtol=rtol, atol=atol,
                         max_step=max_step)


@dataclasses.dataclass(frozen=True)
class DenseBDF:
    """Integration strategy of a pdepe-style method of lines: scipy's BDF with its own dense
    finite-difference Jacobian (one RHS call per column, dense LU); same system, same tolerances."""

    name = "BDF, dense finite-difference Jacobian"

    def __call__(self, fun, jac, t_span, y0, t_eval, rtol, atol, max_step):
        return solve_ivp(fun, t_span, y0, method="BDF", t_eval=t_eval, rtol=rtol, atol=atol, max_step=max_step)


def run(scene, grid: Grid | None = None, h_min: float | None = None, t_eval=None, integrator=None) -> Result:
    """Integrate a scene's model from its initial state to ``t_end``.

    Parameters
    ----------
    scene : scene.Scene
        Resolved scene; ``scene.model`` holds the numerics and model switches.
    grid : Grid, optional
        Overrides the scene's grid (for convergence studies).
    h_min : float, optional
        Depth at rest; default ``scene.depth`` (a DEM-matched case passes the DEM's
        flowing solid volume per base area over phi_max).
    t_eval : array, optional
        Output times; default from ``scene.output``.
    integrator : callable, optional
        Integration strategy ``(fun, jac, t_span, y0, t_eval, rtol, atol, max_step) -> OdeResult``
        (a result with ``t, y, status, message, nfev, njev, nlu``, as scipy's ``solve_ivp``); default
        :class:`BandedBDF`; :class:`SparseBDF` is scipy's BDF untouched, :class:`DenseBDF` the
        pdepe-style baseline.
    """
    check_flow_window(scene)
    system = build_system(scene, grid=grid, h_min=h_min)
    init = scene.init
    t0 = float(init.get("time", 0.0)) if isinstance(init, dict) else 0.0
    f0, v0 = initial_fractions(init, system.grid, system.diameters, scene.fractions, scene.species_names)
    if v0 is None:
        # from rest, or sheared as the DEM layer it is matched to (scene.start_shear)
        v0 = scene.start_shear * system.grid.centres
    y0 = system.pack(f0, v0)
    check_numerical_range(scene, system, y0)
    times = output_times(scene, t0) if t_eval is None else np.asarray(t_eval, dtype=float)
    num = scene.model["numerics"]
    counter = {"rhs": 0, "t": t0, "steps": 0}
    # phi of the last state evaluated: where the next dilatancy sweeps start (a warm start)
    last = {"phi_c": None}
    # phi at the latest evaluation at each time the integration stepped to (the last Newton
    # iterate, within a correction of the accepted state): where the output states' sweeps start
    step_phi = {"t": [], "phi_c": []}
    integrator = integrator or BandedBDF()

    def fun(t, y):
        counter["rhs"] += 1
        new_step = t > counter["t"]
        if new_step:
            # time steps: attempts past the furthest time reached (the retries of a rejected
            # step stay below it); about the accepted steps, exact when none is rejected
            counter["steps"] += 1
            counter["t"] = t
        out, fl = system.rhs(y, return_fields=True, start=last["phi_c"], **system.time_keywords(t))
        last["phi_c"] = fl["phi_c"]
        if system.field_model.nonlocal_fields:
            # the last time recorded is the furthest reached, counter["t"]
            if new_step or not step_phi["t"]:
                step_phi["t"].append(t)
                step_phi["phi_c"].append(fl["phi_c"])
            elif t == counter["t"]:
                step_phi["phi_c"][-1] = fl["phi_c"]
        return out

    # the bordered (exact dilatancy) Jacobian needs continuum.newton's BDF; scipy's own classes
    # (SparseBDF) take the banded frozen one
    jacobian = system.jacobian if isinstance(integrator, BandedBDF) else system.colouring.matrix

    def jac(t, y):
        return jacobian(y, start=last["phi_c"], t=t)

    start = time.perf_counter()
    try:
        sol = integrator(fun, jac, (t0, scene.t_end), y0, times, num["rtol"], num["atol"],
                         num["max_step"] if num["max_step"] > 0 else np.inf)
    except (RuntimeError, ValueError, np.linalg.LinAlgError) as exc:
        raise IntegrationError(counter["t"], f"{type(exc).__name__}: {exc}") from exc
    wall = time.perf_counter() - start
    if sol.status != 0:
        reached = np.asarray(sol.t, dtype=float)          # a list when no output time was reached
        t_reached = float(reached[-1]) if reached.size else t0
        raise IntegrationError(t_reached, sol.message)
    if not np.all(np.isfinite(sol.y)):
        bad = int(np.argmax(~np.all(np.isfinite(sol.y), axis=0)))
        raise IntegrationError(float(sol.t[bad]), "the solution became non-finite")
    return assemble(scene, system, sol, wall, counter, step_phi)


def output_fields(system: System, f, v, start, t=None) -> dict:
    """``phi_c``, ``h`` and ``gd`` of the output states ``(T, ...)`` at their times ``t`` (``start``: phi
    where their sweeps begin); with a given flow also ``v_c``, its velocity at the cells."""
    fl = system.fields(f, v, start=start, t=t)
    out = {"phi_c": fl["phi_c"], "h": np.broadcast_to(fl["h"], fl["phi_c"].shape[:1]), "gd": fl["gd"]}
    if "v_c" in fl:
        out["v_c"] = fl["v_c"]
    return out


def bounded_fractions(f: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Output states moved into [0, 1], each species' inventory kept to round-off (every formulation).

    The N-species form's flux limiter keeps its states within [0, 1] to BDF's tolerance, not to
    round-off (a trace species at 1e-9 below 0: tern-2-comp-b -4.7e-9). With one species
    eliminated (``model.evolve``), the state holds the evolved fractions and
    BDF controls their error relative to their size: next to 1 (the top cells of solveL, where
    f_L -> 1) that is ``rtol`` absolute, so the eliminated ``1 - f_L``, whose own value there is
    ~1e-11, comes out at +-1e-5 (binary-r2-fL0.95-solveL: -2.7e-5 before). No limiter of the
    fluxes can bound an implicit integrator's states (clipping the fractions in the exchanges
    takes away the pull back into [0, 1] and leaves 1e-2), so each output state that leaves
    [0, 1] is projected: negative fractions to 0, the cell renormalised to ``sum_i f_i = 1``, then
    the inventory each species gained or lost moved back between species in proportion to what
    each cell holds of the one that gained (never beyond what it holds: every f stays in [0, 1]).
    States within [0, 1] are returned unchanged.

    Parameters
    ----------
    f : array (T, N, nc)
        Fractions of every species (evolved and eliminated), ``sum_i f_i = 1`` per cell.
    widths : array (nc,)
        Cell widths (in xi), the weights of the inventories.
    """
    f = np.array(f, dtype=float)
    for k in np.flatnonzero((f < 0.0).any(axis=(1, 2))):
        state = f[k]
        inventory = state @ widths                                    # (N,)
        g = np.maximum(state, 0.0)
        g /= g.sum(axis=0, keepdims=True)
        gained = g @ widths - inventory                               # sums to 0 over species
        donors, takers = np.flatnonzero(gained > 0.0), np.flatnonzero(gained < 0.0)
        total = gained[donors].sum()
        for i in donors:
            share = g[i] / (g[i] @ widths)                            # per unit inventory of i
            for j in takers:
                moved = gained[i] * (-gained[j] / total) * share
                g[i] -= moved
                g[j] += moved
        f[k] = g
    return f


def assemble(scene, system: System, sol, wall: float, counter: dict, step_phi: dict | None = None) -> Result:
    """The output states' fields and the run's statistics as a :class:`Result`.

    ``step_phi``: ``{"t": [...], "phi_c": [...]}``, phi of states the integration evaluated;
    each output state's dilatancy sweeps start from the linear interpolation in time between
    the two that bracket it (fewer sweeps; the fields agree to the sweeps' tolerance).
    """
    Y = sol.y.T                                   # (T, n)
    f, v = system.unpack(Y)
    f = bounded_fractions(f, system.grid.widths)
    start = None
    if step_phi and len(step_phi["t"]) > 1:
        # linear in time between the recorded states that bracket each output time
        t_rec, phi_rec = np.asarray(step_phi["t"]), np.asarray(step_phi["phi_c"])
        k = np.clip(np.searchsorted(t_rec, sol.t, side="right") - 1, 0, t_rec.size - 2)
        w = np.clip((sol.t - t_rec[k]) / (t_rec[k + 1] - t_rec[k]), 0.0, 1.0)[:, None]
        start = (1.0 - w) * phi_rec[k] + w * phi_rec[k + 1]
    fl = output_fields(system, f, v, start, t=sol.t)
    if v is None and "v_c" in fl:
        # a given flow: its own velocity at the cells, at the output times
        v = np.array(fl["v_c"])
    elif v is None:
        # prescribed velocity: integrate the face shear rates from the no-slip base
        y_f = fl["h"][:, None] * system.grid.faces[None, :]
        gd = fl["gd"]
        v_faces = np.concatenate([np.zeros((Y.shape[0], 1)),
                                  np.cumsum(0.5 * (gd[:, 1:] + gd[:, :-1]) * np.diff(y_f, axis=1), axis=1)], axis=1)
        v = 0.5 * (v_faces[:, 1:] + v_faces[:, :-1])
    w = system.grid.widths
    inventory = f @ w                              # (T, N)
    stats = {
        "wall_time_s": wall,
        "steps": int(counter.get("steps", 0)),
        "rhs_evaluations": int(counter.get("rhs", sol.nfev)),
        "jacobian_evaluations": int(sol.njev),
        "lu_decompositions": int(sol.nlu),
        "cells": int(system.grid.cells),
        # the material the layer holds: solid volume per base area (d_s)
        "solid_depth": solid_depth_at_rest(system.h_min, system.params["phi_max"]),
        "sum_f_error": float(np.max(np.abs(f.sum(axis=1) - 1.0))),
        # against the scene's overall fractions (a start that does not hold them shows here),
        # and the drift from the start alone (the scheme's conservation)
        "inventory_error": float(np.max(np.abs(inventory - np.asarray(scene.fractions, dtype=float)))),
        "inventory_drift": float(np.max(np.abs(inventory - inventory[0]))),
        "f_min": [float(x) for x in f.min(axis=(0, 2))],
        "f_max": [float(x) for x in f.max(axis=(0, 2))],
        "t_end": float(sol.t[-1]),
    }
    return Result(names=list(scene.species_names), diameters=system.diameters, t=sol.t, xi=system.grid.centres,
                  widths=w, f=f, v=v, phi=np.array(fl["phi_c"]), h=np.broadcast_to(fl["h"], sol.t.shape).copy(),
                  stats=stats)


def write_table(frame: pd.DataFrame, path) -> None:
    """Write a model table as CSV, numbers with 8 significant digits (a NaN as an empty field)."""
    frame.to_csv(path, index=False, float_format="%.8g")


def write_outputs(result: Result, scene, outdir, tables: tuple[pd.DataFrame, pd.DataFrame] | None = None
                  ) -> dict[str, Path]:
    """Write timeseries.csv, profiles.csv and run.json to ``outdir``.

    ``tables``: ``(result.timeseries(), result.profiles(scene.profile_times()))`` when the
    caller has them already (they are made again otherwise).
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = {"timeseries": outdir / "timeseries.csv", "profiles": outdir / "profiles.csv", "run": outdir / "run.json"}
    timeseries, profiles = tables if tables is not None else (result.timeseries(),
                                                               result.profiles(scene.profile_times()))
    write_table(timeseries, paths["timeseries"])
    write_table(profiles, paths["profiles"])
    info = dict(result.stats, scene=scene.name, parameters=scene.parameters.describe(),
                calibrated=scene.parameters.calibrated)
    paths["run"].write_text(json.dumps(info, indent=2))
    return paths
