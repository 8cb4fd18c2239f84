"""Accuracy and robustness studies of the continuum solver: work-precision and suite cases.

:func:`work_precision` runs one scene on grids from coarse to fine and with solver
tolerances from loose to tight, and measures each run's error against a much finer
reference run and its cost (wall time, right-hand side evaluations):

- ``err_ycom``: ``max_t max_i |y_com,i - y_com,i^ref|`` over the output times (d_s);
- ``err_f``: ``max_t max_i int_0^1 |f_i - P f_i^ref| dxi`` (L1 in ``xi = y/h``), where
  ``P f^ref`` is the reference projected conservatively onto the run's cells (exact cell
  averages of the piecewise-constant reference), at the profile times;
- ``err_f_max``: the same with the largest cell difference instead of the integral.

- ``err_ycom_time``: the time-integration error alone, ``max |y_com - y_com^tight|`` against
  the same grid at the tightest tolerance.

The observed convergence order in space is the least-squares slope of ``log err`` against
``log cells`` at the tightest tolerance (the time error is then far below the space error),
and the order in the tolerance the slope of ``log err_ycom_time`` against ``log rtol`` on the
finest grid (1 means the error follows the tolerance).

:func:`run_case` runs one scene of a stiff/extreme suite and returns its outcome (finished,
refused before integrating, or failed) with steps, wall time, conservation errors and the
bounds of every ``f_i``, without raising.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from typing import Sequence

import numpy as np
import pandas as pd

from .grid import Grid, stretched_grid
from .solver import IntegrationError, ModelError, Result, output_times, run

#: absolute tolerance of a study run, as a fraction of its relative tolerance (the scene default
#: is atol/rtol = 1e-8/1e-5 = 1e-3: f is O(1), v O(1) in sqrt(g d_s))
ATOL_PER_RTOL = 1e-3


def project_cells(values: np.ndarray, faces_from: np.ndarray, faces_to: np.ndarray) -> np.ndarray:
    """Cell averages on ``faces_to`` of a piecewise-constant field on ``faces_from``.

    Parameters
    ----------
    values : array (..., n_from)
        Cell values on the cells ``[faces_from[k], faces_from[k+1]]``.
    faces_from, faces_to : arrays
        Increasing faces spanning the same interval (here ``xi in [0, 1]``).

    Returns
    -------
    array (..., n_to)
        Exact averages over the target cells: the cumulative integral of the source is
        piecewise linear in ``xi``, so interpolating it at the target faces is exact.
    """
    values = np.asarray(values, dtype=float)
    cum = np.concatenate([np.zeros(values.shape[:-1] + (1,)),
                          np.cumsum(values * np.diff(faces_from), axis=-1)], axis=-1)
    flat = cum.reshape(-1, cum.shape[-1])
    at = np.stack([np.interp(faces_to, faces_from, row) for row in flat]).reshape(values.shape[:-1] + (faces_to.size,))
    return np.diff(at, axis=-1) / np.diff(faces_to)


def solution_errors(result: Result, reference: Result, faces: np.ndarray, ref_faces: np.ndarray,
                    profile_times: Sequence[float]) -> dict[str, float]:
    """``err_ycom``, ``err_f`` and ``err_f_max`` of ``result`` against ``reference`` (module doc).

    Both must share their output times; ``faces`` are the result's cell faces in ``xi``.
    """
    if result.t.shape != reference.t.shape or np.max(np.abs(result.t - reference.t)) > 1e-9:
        raise ValueError("result and reference have different output times")
    err_ycom = float(np.nanmax(np.abs(result.y_com() - reference.y_com())))
    idx = sorted({int(np.argmin(np.abs(result.t - t))) for t in profile_times})
    ref_on = project_cells(reference.f[idx], ref_faces, faces)             # (T, N, nc)
    diff = np.abs(result.f[idx] - ref_on)
    return {"err_ycom": err_ycom, "err_f": float(np.max(diff @ np.diff(faces))), "err_f_max": float(diff.max())}


def observed_order(resolution: Sequence[float], errors: Sequence[float]) -> float:
    """Least-squares slope ``p`` of ``log err = c - p log resolution`` (NaN with fewer than two finite points)."""
    x, e = np.asarray(resolution, dtype=float), np.asarray(errors, dtype=float)
    ok = np.isfinite(e) & (e > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(-np.polyfit(np.log(x[ok]), np.log(e[ok]), 1)[0])


def work_precision_front(table: pd.DataFrame, cost: str = "wall_time_s", error: str = "err_ycom") -> np.ndarray:
    """Rows on the work-precision front: no other run is both cheaper and more accurate (ties kept)."""
    c = table[cost].to_numpy(float) if cost in table else np.full(len(table), np.nan)
    e = table[error].to_numpy(float) if error in table else np.full(len(table), np.nan)
    ok = np.isfinite(c) & np.isfinite(e)
    front = np.zeros(len(table), dtype=bool)
    for k in np.flatnonzero(ok):
        dominated = ok & (c <= c[k]) & (e <= e[k]) & ((c < c[k]) | (e < e[k]))
        front[k] = not dominated.any()
    return front


@dataclasses.dataclass
class WorkPrecision:
    """A work-precision study of one scene; ``table`` has one row per (cells, rtol) run."""

    scene: str
    table: pd.DataFrame
    reference: dict
    default: dict
    order_space: dict
    order_rtol: dict

    def to_dict(self) -> dict:
        return {"scene": self.scene, "reference": self.reference, "default": self.default,
                "order_space": self.order_space, "order_rtol": self.order_rtol,
                "runs": self.table.to_dict(orient="records")}


def _with_numerics(scene, rtol: float):
    return scene.with_changes(model={**scene.model, "numerics": {**scene.model["numerics"], "rtol": float(rtol),
                                                                "atol": float(rtol) * ATOL_PER_RTOL}})


def work_precision(scene, cells: Sequence[int] = (36, 72, 144, 288), rtols: Sequence[float] = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7),
                   reference_cells: int | None = None, reference_rtol: float = 1e-8) -> WorkPrecision:
    """Error against wall time of one scene over grids and tolerances (module doc).

    Parameters
    ----------
    scene : scene.Scene
        Resolved scene; its ``model.numerics`` (cells, rtol, surface_refinement) are the
        defaults marked in the table (``is_default``), and the scene default run is always
        included. Every grid is :func:`continuum.grid.stretched_grid` with the scene's
        ``surface_refinement``; ``atol = rtol *`` :data:`ATOL_PER_RTOL`.
    cells, rtols : sequences
        Grids and relative tolerances; every combination runs.
    reference_cells : int, optional
        Cells of the reference run; default four times the finest grid (its error is then
        1/16 of the finest grid's at second order).
    reference_rtol : float
        Relative tolerance of the reference run.

    Returns
    -------
    WorkPrecision
        ``table`` columns: ``cells, rtol, atol, wall_time_s, rhs_evaluations, steps,
        err_ycom, err_f, err_f_max, err_ycom_time, sum_f_error, is_default, on_front`` (no
        other run both cheaper in wall time and more accurate in y_com: :func:`work_precision_front`).
    """
    num = scene.model["numerics"]
    refine = float(num["surface_refinement"])
    default = {"cells": int(num["cells"]), "rtol": float(num["rtol"]), "atol": float(num["atol"])}
    cells = sorted(set(int(c) for c in cells) | {default["cells"]})
    rtols = sorted(set(float(r) for r in rtols) | {default["rtol"]}, reverse=True)
    reference_cells = int(reference_cells or 4 * max(cells))
    times = output_times(scene)
    ref_grid = stretched_grid(reference_cells, refine)
    start = time.perf_counter()
    ref = run(_with_numerics(scene, reference_rtol), grid=ref_grid, t_eval=times)
    reference = {"cells": reference_cells, "rtol": reference_rtol, "atol": reference_rtol * ATOL_PER_RTOL,
                 "wall_time_s": time.perf_counter() - start, "rhs_evaluations": ref.stats["rhs_evaluations"],
                 "y_com_end": {n: float(y) for n, y in zip(ref.names, ref.y_com()[-1])}}
    rows = []
    for n in cells:
        grid = stretched_grid(n, refine)
        tightest = None                               # this grid at the tightest rtol (rtols descend)
        results = []
        for rtol in rtols:
            is_default = n == default["cells"] and math.isclose(rtol, default["rtol"])
            sc = scene if is_default else _with_numerics(scene, rtol)
            row = {"cells": n, "rtol": rtol, "atol": sc.model["numerics"]["atol"], "is_default": is_default}
            try:
                r = run(sc, grid=grid, t_eval=times)
            except IntegrationError as exc:
                rows.append({**row, "wall_time_s": float("nan"), "error": str(exc)})
                continue
            tightest = r
            results.append((len(rows), r))
            rows.append({**row, "wall_time_s": r.stats["wall_time_s"], "rhs_evaluations": r.stats["rhs_evaluations"],
                         "steps": r.stats["steps"], "sum_f_error": r.stats["sum_f_error"],
                         **solution_errors(r, ref, grid.faces, ref_grid.faces, scene.profile_times())})
        for k, r in results:
            # the time-integration error alone: against the same grid at the tightest tolerance
            rows[k]["err_ycom_time"] = float(np.nanmax(np.abs(r.y_com() - tightest.y_com()))) if r is not tightest else float("nan")
    table = pd.DataFrame(rows)
    table["on_front"] = work_precision_front(table)
    tight = table[np.isclose(table["rtol"], min(rtols))]
    fine = table[table["cells"] == max(cells)]
    order_space = {k: observed_order(tight["cells"], tight[k]) for k in ("err_ycom", "err_f")}
    order_rtol = {"err_ycom_time": observed_order(1.0 / fine["rtol"], fine["err_ycom_time"])}
    return WorkPrecision(scene.name, table, reference, default, order_space, order_rtol)


def run_case(scene, grid: Grid | None = None) -> dict:
    """Run one suite case; never raises for a model refusal or a failed integration.

    Returns
    -------
    dict
        ``case, outcome`` (``finished`` | ``refused`` (ModelError, before integrating) |
        ``failed`` (IntegrationError)), ``message``, ``steps``, ``rhs_evaluations``,
        ``wall_time_s`` (whole call), ``sum_f_error``, ``inventory_error``, ``f_min``,
        ``f_max`` (per species, over all output times), ``t_reached``.
    """
    out = {"case": scene.name, "species": list(scene.species_names), "message": ""}
    start = time.perf_counter()
    try:
        r = run(scene, grid=grid)
    except ModelError as exc:
        return {**out, "outcome": "refused", "message": str(exc), "wall_time_s": time.perf_counter() - start,
                "t_reached": 0.0}
    except IntegrationError as exc:
        return {**out, "outcome": "failed", "message": str(exc), "wall_time_s": time.perf_counter() - start,
                "t_reached": exc.t_reached}
    s = r.stats
    return {**out, "outcome": "finished", "wall_time_s": time.perf_counter() - start, "t_reached": s["t_end"],
            "steps": s["steps"], "rhs_evaluations": s["rhs_evaluations"], "cells": s["cells"],
            "sum_f_error": s["sum_f_error"], "inventory_error": s["inventory_error"],
            "f_min": s["f_min"], "f_max": s["f_max"],
            "y_com_end": [float(y) for y in r.y_com()[-1]], "h_end": float(r.h[-1])}


def run_suite(scenes) -> tuple[list[dict], pd.DataFrame]:
    """Every case of a stiff/extreme suite at its own grid and t_end (:func:`run_case`, with the
    scene's ``description``), and the table of them: one row per case, each species' bounds
    of ``f`` and the message last."""
    rows = []
    for sc in scenes:
        out = run_case(sc)
        out["description"] = sc.data["description"]
        rows.append(out)
        print(f"{out['case']}: {out['outcome']} in {out['wall_time_s']:.2f} s {out['message']}", file=sys.stderr)
    flat = []
    for r in rows:
        row = {k: r.get(k) for k in ("case", "outcome", "cells", "steps", "rhs_evaluations", "wall_time_s",
                                     "sum_f_error", "inventory_error", "t_reached")}
        for name, lo, hi in zip(r["species"], r.get("f_min", []), r.get("f_max", [])):
            row[f"f_min_{name}"], row[f"f_max_{name}"] = lo, hi
        row["message"] = r["message"]
        flat.append(row)
    table = pd.DataFrame(flat)
    table = table[[c for c in table.columns if c != "message"] + ["message"]]     # species bounds before the message
    return rows, table
