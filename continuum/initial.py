"""Initial states: well-mixed, small-near-base, large-near-base, or a profile table."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .grid import Grid


def layered(grid: Grid, fractions, order) -> np.ndarray:
    """Species stacked in layers from the base in ``order``, layer thickness = overall fraction.

    Cells cut by an interface get the exact overlap, so every inventory equals its fraction.
    """
    fractions = np.asarray(fractions, dtype=float)
    f = np.zeros((fractions.size, grid.cells))
    lo = 0.0
    a, b = grid.faces[:-1], grid.faces[1:]
    for i in order:
        hi = lo + fractions[i]
        f[i] = np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0.0, None) / grid.widths
        lo = hi
    return f / f.sum(axis=0, keepdims=True)


def initial_fractions(kind, grid: Grid, diameters, fractions, names=None):
    """Fractions ``(N, cells)`` and optional velocity ``(cells,)`` for an initial state.

    Parameters
    ----------
    kind : ``"mixed"``, ``"snb"``, ``"lnb"`` or a mapping ``{"table": path, ...}``
        A table is a CSV with ``xi`` (0..1) or ``y`` (d_s; the layer height is its ``h``
        column or the top bin edge) and ``f_<name>`` columns, optionally ``v``; when it
        holds several times, the last is used.
    """
    d = np.asarray(diameters, dtype=float)
    fr = np.asarray(fractions, dtype=float)
    if kind == "mixed":
        return np.repeat(fr[:, None], grid.cells, axis=1), None
    if kind == "snb":
        return layered(grid, fr, np.argsort(d, kind="stable")), None
    if kind == "lnb":
        return layered(grid, fr, np.argsort(-d, kind="stable")), None
    if isinstance(kind, dict) and "table" in kind:
        return from_table(kind["table"], grid, names, use_velocity=kind.get("velocity", True))
    raise ValueError(f"unknown initial state {kind!r}")


def from_table(path, grid: Grid, names, use_velocity: bool = True):
    """Cell-averaged fractions (and velocity) from a profile table (e.g. binned DEM)."""
    table = pd.read_csv(path)
    if "t" in table.columns:
        table = table[table["t"] == table["t"].max()]
    missing = [f"f_{n}" for n in names if f"f_{n}" not in table.columns]
    if missing:
        raise ValueError(f"{path}: profile table lacks columns {missing}")
    if "xi" in table.columns:
        xi = table["xi"].to_numpy(float)
    elif "y" in table.columns:
        y = table["y"].to_numpy(float)
        if "h" in table.columns:
            top = float(table["h"].iloc[0])
        else:
            top = y.max() + 0.5 * (y[-1] - y[-2]) if y.size > 1 else 2 * y.max()
        xi = y / top
    else:
        raise ValueError(f"{path}: profile table needs an 'xi' or a 'y' column")
    order = np.argsort(xi)
    xi = xi[order]
    f = np.vstack([np.interp(grid.centres, xi, np.clip(table[f"f_{n}"].to_numpy(float)[order], 0, 1)) for n in names])
    total = f.sum(axis=0, keepdims=True)
    if np.any(total <= 0):
        raise ValueError(f"{path}: concentrations vanish somewhere in the layer")
    f = f / total
    v = None
    if use_velocity and "v" in table.columns:
        v = np.interp(grid.centres, xi, table["v"].to_numpy(float)[order])
    return f, v
