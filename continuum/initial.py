"""Initial states: well-mixed, small-near-base, large-near-base, or a profile table."""

from __future__ import annotations

import numpy as np

from scene import read_init_table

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
    kind : ``"mixed"``, ``"snb"``, ``"lnb"`` or a resolved scene's ``init`` mapping ``{"table": path, ...}``
        A table is a CSV with ``xi`` (0..1) or ``y`` (d_s; the layer height is its ``h``
        column or the top bin edge) and ``f_<name>`` columns, optionally ``v`` and ``t`` (the
        rows at ``kind["time"]`` are used); read and checked by :func:`scene.read_init_table`.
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
        renormalise = kind.get("inventory") == "renormalise"
        return from_table(kind["table"], grid, names, use_velocity=kind.get("velocity", True),
                          time=float(kind.get("time", 0.0)), fractions=fr if renormalise else None)
    raise ValueError(f"unknown initial state {kind!r}")


def from_table(path, grid: Grid, names, use_velocity: bool = True, time: float = 0.0, fractions=None):
    """Cell-averaged fractions (and velocity) from a profile table (e.g. binned DEM) at ``time``;
    with ``fractions``, rescaled so that the inventories equal them (``init.inventory: renormalise``)."""
    table = read_init_table(path, names, time, origin=str(path), use_velocity=use_velocity)
    return table.on_cells(grid.centres, grid.widths, fractions), table.velocity_on(grid.centres)
