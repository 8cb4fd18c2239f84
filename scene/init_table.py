"""Initial profile tables (``init: {table: CSV, time: T}``): one reader for the checks and the solver.

A table is a CSV with ``xi`` (0..1) or ``y`` (d_s; the layer height is its ``h`` column or
the top bin edge) and ``f_<species>`` columns, optionally ``v`` and ``t``. With a ``t``
column the rows at ``init.time`` are the state; ``init.time`` must be one of its times.

Its inventory (``int f_i dxi``, the measure the model conserves) must hold the scene's
fractions within :data:`INVENTORY_TOLERANCE` (relative); ``init.inventory: renormalise``
instead rescales the table to them (iterative proportional fitting: every cell still sums
to 1) and the run says so.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .errors import SceneError

#: largest relative difference of a table's inventory from the scene's fractions
INVENTORY_TOLERANCE = 0.02
#: cells of the uniform grid on which a table's inventory is measured
INVENTORY_CELLS = 2000
#: f may exceed [0, 1] by this much (rounding of a written table)
BOUND_SLACK = 1e-6


@dataclasses.dataclass(frozen=True)
class InitTable:
    """A validated initial state: rows sorted by ``xi``; ``f`` is (N, rows), ``v`` (rows,) or None."""

    path: str
    xi: np.ndarray
    f: np.ndarray
    v: np.ndarray | None

    def on_cells(self, centres, widths, fractions: Sequence[float] | None = None):
        """Fractions (N, cells) at cell ``centres`` (xi), each cell summing to 1; with ``fractions``
        rescaled so that the inventories ``f @ widths`` equal them."""
        centres, widths = np.asarray(centres, float), np.asarray(widths, float)
        f = np.vstack([np.interp(centres, self.xi, fi) for fi in self.f])
        f = f / f.sum(axis=0, keepdims=True)
        if fractions is not None:
            f = _fit_inventory(f, widths, np.asarray(fractions, float))
        return f

    def velocity_on(self, centres):
        return None if self.v is None else np.interp(np.asarray(centres, float), self.xi, self.v)

    def inventory(self) -> np.ndarray:
        """``int f_i dxi`` on a fine uniform grid, per species."""
        widths = np.full(INVENTORY_CELLS, 1.0 / INVENTORY_CELLS)
        centres = (np.arange(INVENTORY_CELLS) + 0.5) / INVENTORY_CELLS
        return self.on_cells(centres, widths) @ widths


def _fit_inventory(f: np.ndarray, widths: np.ndarray, fractions: np.ndarray, tol: float = 1e-13) -> np.ndarray:
    """Scale species rows to the target inventories and renormalise cells, until both hold."""
    w = widths / widths.sum()
    for _ in range(10000):
        f = f * (fractions / (f @ w))[:, None]
        f = f / f.sum(axis=0, keepdims=True)
        if np.max(np.abs(f @ w - fractions)) < tol:
            break
    return f


def read_init_table(path: str | Path, names: Sequence[str], time: float, origin: str,
                    use_velocity: bool = True) -> InitTable:
    """Read and check an initial profile table; raises :class:`SceneError` naming ``init.*``."""
    import pandas as pd

    def refuse(field, reason):
        raise SceneError(origin, f"init.{field}", f"{path}: {reason}")

    try:
        table = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        refuse("table", "empty file (no header, no rows)")
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        refuse("table", f"not a readable CSV ({' '.join(str(exc).split())})")
    except OSError as exc:
        refuse("table", f"cannot read: {exc.strerror or exc}")
    if table.empty:
        refuse("table", "header only, no rows")
    if "t" in table.columns:
        t = pd.to_numeric(table["t"], errors="coerce").to_numpy(float)
        times = np.unique(t[np.isfinite(t)])
        match = np.isclose(t, time, rtol=1e-9, atol=1e-9)
        if not match.any():
            shown = ", ".join(f"{x:g}" for x in times[:8]) + (" ..." if times.size > 8 else "")
            refuse("time", f"the table holds no state at t = {time:g} (its times: {shown or 'none'})")
        table = table[match]
    missing = [f"f_{n}" for n in names if f"f_{n}" not in table.columns]
    if missing:
        refuse("table", f"lacks the columns {missing} (one f_<species> per species)")
    coord = "xi" if "xi" in table.columns else "y" if "y" in table.columns else None
    if coord is None:
        refuse("table", "needs an 'xi' or a 'y' column")

    def numbers(col, rows=None):
        x = pd.to_numeric(table[col], errors="coerce").to_numpy(float)
        sel = np.ones(x.size, bool) if rows is None else rows
        if not np.all(np.isfinite(x[sel])):
            row = int(np.flatnonzero(sel & ~np.isfinite(x))[0])
            refuse("table", f"column {col} holds a missing or non-numeric value ('{table[col].iloc[row]}')")
        return x

    if coord == "xi":
        xi = numbers("xi")
        if xi.min() < 0 or xi.max() > 1:
            refuse("table", f"xi must lie in [0, 1], it spans [{xi.min():g}, {xi.max():g}]")
    else:
        y = numbers("y")
        if y.min() < 0:
            refuse("table", f"y must be >= 0 (height above the base), got {y.min():g}")
        if "h" in table.columns:
            top = float(numbers("h")[0])
        else:
            ys = np.unique(y)
            top = ys[-1] + 0.5 * (ys[-1] - ys[-2]) if ys.size > 1 else 2 * ys[-1]
        if not top > 0:
            refuse("table", f"the layer height must be positive, got {top:g}")
        xi = y / top
    # the layer is 0 <= xi <= 1; bins above its surface (binned DEM) count only as the
    # nearest neighbour of the top cells
    rows = xi <= 1.0
    if not rows.any():
        refuse("table", "no row lies inside the layer (0 <= y <= h)")
    if (~rows).any():
        above = np.flatnonzero(~rows)[np.argmin(xi[~rows])]
        f_above = np.array([pd.to_numeric(table[f"f_{n}"], errors="coerce").iloc[above] for n in names], float)
        rows[above] = bool(np.all(np.isfinite(f_above)) and f_above.sum() > 0)
    values = {f"f_{n}": numbers(f"f_{n}", rows)[rows] for n in names}
    if use_velocity and "v" in table.columns:
        values["v"] = numbers("v", rows)[rows]
    xi = xi[rows]
    f = np.vstack([values[f"f_{n}"] for n in names])
    lo, hi = f.min(axis=1), f.max(axis=1)
    for n, a, b in zip(names, lo, hi):
        if a < -BOUND_SLACK or b > 1 + BOUND_SLACK:
            refuse("table", f"f_{n} must lie in [0, 1], it spans [{a:g}, {b:g}]")
    f = np.clip(f, 0.0, 1.0)
    if np.any(f.sum(axis=0) <= 0):
        refuse("table", "every f vanishes in some row: the composition is undefined there")
    order = np.argsort(xi, kind="stable")
    v = values.get("v")
    return InitTable(str(path), xi[order], f[:, order], None if v is None else v[order])


def check_init_table(data: Mapping, origin: str) -> tuple[InitTable, str | None]:
    """Check a resolved scene mapping's table against its species, fractions and times.

    Returns the table and a note when it was renormalised (``init.inventory: renormalise``).
    """
    init = data["init"]
    names = [s["name"] for s in data["species"]]
    fractions = np.array([s["fraction"] for s in data["species"]], float)
    time = float(init["time"])
    if not 0 <= time < data["t_end"]:
        raise SceneError(origin, "init.time", f"must lie in [0, t_end = {data['t_end']:g}), got {time:g}")
    table = read_init_table(init["table"], names, time, origin, use_velocity=init["velocity"])
    held = table.inventory()
    present = held > 0
    if not present.all():
        absent = [n for n, p in zip(names, present) if not p]
        raise SceneError(origin, "init.table", f"{init['table']}: holds none of {absent}, "
                                               f"whose scene fractions are positive")
    off = np.abs(held - fractions) / fractions
    shown = ", ".join(f"{n} {h:.4g}" for n, h in zip(names, held))
    wanted = ", ".join(f"{n} {x:.4g}" for n, x in zip(names, fractions))
    if init["inventory"] == "renormalise":
        return table, f"init.table renormalised to the scene's fractions ({wanted}); it held {shown}"
    if off.max() > INVENTORY_TOLERANCE:
        raise SceneError(origin, "init.table",
                         f"{init['table']}: holds {shown}, the scene's fractions are {wanted} (off by "
                         f"{100 * off.max():.3g} %, more than {100 * INVENTORY_TOLERANCE:g} %); fix the table "
                         f"or the fractions, or set init.inventory: renormalise")
    return table, None
