"""Given flow tables (``model.velocity: given``, ``model.given_flow: CSV``): one reader for the checks and the solver.

The table prescribes the flow through which the model's species move (no momentum is solved):
a CSV with the columns ``t, y, phi, v, h``, one block of rows per time ``t`` (times increasing
down the file), ``y`` the bin centres in d_s above the base, ``phi`` the solids fraction, ``v``
the downhill velocity in sqrt(g d_s) and ``h`` the layer height of that time in d_s (the same
on every row of its block). Further columns (``f_<species>``, counts) are ignored. It is the
layout the DEM analysis writes as ``results/<case>/dem/flow.csv`` (seed mean per frame), whose
bins above the layer have no material: a row with an empty (NaN) ``y``, ``phi`` or ``v`` is
left out of its time's block.

The table must span the run, ``[t0, t_end]`` (``t0`` the start, ``init.time``); each time
needs at least :data:`MIN_ROWS` rows.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Mapping

import numpy as np

from .errors import SceneError

#: the columns a given flow table must have
COLUMNS = ("t", "y", "phi", "v", "h")
#: rows a time's block needs (linear interpolation in y)
MIN_ROWS = 2
#: relative spread of ``h`` within one block that is still "the same h" (tables are written
#: with 8 significant digits)
H_SPREAD = 1e-6
#: the table's times may miss the run's ends by this much (relative to the run's duration):
#: rounding of a written table
TIME_SLACK = 1e-9

FIELD = "model.given_flow"


@dataclasses.dataclass(frozen=True)
class GivenFlowTable:
    """A validated given flow: per table time its block of rows, sorted by ``y``.

    Attributes
    ----------
    path : str
        The file read.
    t : ndarray (T,)
        Table times, strictly increasing, sqrt(d_s/g).
    h : ndarray (T,)
        Layer height at each time, d_s (> 0).
    y, phi, v : tuple of T ndarrays
        Each time's bin centres (d_s above the base, strictly increasing), solids fraction in
        (0, 1] and downhill velocity (sqrt(g d_s)); at least :data:`MIN_ROWS` rows each.
    """

    path: str
    t: np.ndarray
    h: np.ndarray
    y: tuple
    phi: tuple
    v: tuple

    @property
    def span(self) -> tuple[float, float]:
        """First and last table time."""
        return float(self.t[0]), float(self.t[-1])


def read_given_flow(path: str | Path, origin: str, t_start: float | None = None,
                    t_end: float | None = None) -> GivenFlowTable:
    """Read and check a given flow table; raises :class:`SceneError` naming ``model.given_flow``.

    Parameters
    ----------
    path : str or Path
        The CSV (see the module docstring).
    origin : str
        The scene file, named by a refusal.
    t_start, t_end : float, optional
        The run's time span (sqrt(d_s/g)); when given, the table's times must cover it.
    """
    import pandas as pd

    def refuse(reason):
        raise SceneError(origin, FIELD, f"{path}: {reason}")

    try:
        table = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        refuse("empty file (no header, no rows)")
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        refuse(f"not a readable CSV ({' '.join(str(exc).split())})")
    except OSError as exc:
        refuse(f"cannot read: {exc.strerror or exc}")
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        refuse(f"lacks the columns {missing} (a given flow has {', '.join(COLUMNS)})")
    if table.empty:
        refuse("header only, no rows")

    def numbers(col):
        """The column as floats; an empty field is NaN, text refused (it is no missing value)."""
        x = pd.to_numeric(table[col], errors="coerce").to_numpy(float)
        text = np.isnan(x) & table[col].notna().to_numpy()
        if text.any():
            row = int(np.flatnonzero(text)[0])
            refuse(f"column {col} holds a non-numeric value ('{table[col].iloc[row]}', data row {row + 1})")
        return x

    t, y, phi, v, h = (numbers(c) for c in COLUMNS)
    if not np.all(np.isfinite(t)):
        refuse(f"column t holds a missing or non-finite value (data row {int(np.flatnonzero(~np.isfinite(t))[0]) + 1})")
    if np.any(np.diff(t) < 0):
        row = int(np.flatnonzero(np.diff(t) < 0)[0]) + 1
        refuse(f"times must increase down the file (one block of rows per time): t = {t[row]:g} "
               f"follows t = {t[row - 1]:g} (data row {row + 1})")
    if not np.all(np.isfinite(h)):
        row = int(np.flatnonzero(~np.isfinite(h))[0])
        refuse(f"column h must be finite on every row, got {h[row]:g} at t = {t[row]:g}")
    if np.any(h <= 0):
        row = int(np.flatnonzero(h <= 0)[0])
        refuse(f"the layer height h must be positive, got {h[row]:g} at t = {t[row]:g}")
    times, first = np.unique(t, return_index=True)
    if times.size < 2:
        refuse(f"holds {times.size} time ({', '.join(f'{x:g}' for x in times)}): the flow needs at least 2 "
               f"to interpolate in time")
    ends = np.append(first[1:], t.size)
    blocks_y, blocks_phi, blocks_v, heights = [], [], [], []
    for time, a, b in zip(times, first, ends):
        hb = h[a:b]
        if np.ptp(hb) > H_SPREAD * hb.max():
            refuse(f"h must be the same on every row of a time, at t = {time:g} it spans "
                   f"[{hb.min():g}, {hb.max():g}]")
        yb, pb, vb = y[a:b], phi[a:b], v[a:b]
        # bins without material (above the layer) have no phi or v: not part of the flow
        keep = np.isfinite(yb) & np.isfinite(pb) & np.isfinite(vb)
        yb, pb, vb = yb[keep], pb[keep], vb[keep]
        if yb.size < MIN_ROWS:
            refuse(f"the block at t = {time:g} has {yb.size} row(s) with y, phi and v, at least {MIN_ROWS} needed")
        if yb.min() < 0:
            refuse(f"y must be >= 0 (height above the base), got {yb.min():g} at t = {time:g}")
        if pb.min() <= 0 or pb.max() > 1:
            refuse(f"phi must lie in (0, 1], at t = {time:g} it spans [{pb.min():g}, {pb.max():g}]")
        order = np.argsort(yb, kind="stable")
        yb, pb, vb = yb[order], pb[order], vb[order]
        if np.any(np.diff(yb) <= 0):
            refuse(f"y is repeated within the block at t = {time:g} "
                   f"(y = {yb[np.flatnonzero(np.diff(yb) <= 0)[0]]:g})")
        blocks_y.append(yb)
        blocks_phi.append(pb)
        blocks_v.append(vb)
        heights.append(float(hb[0]))
    flow = GivenFlowTable(path=str(path), t=times, h=np.array(heights), y=tuple(blocks_y), phi=tuple(blocks_phi),
                          v=tuple(blocks_v))
    if t_start is not None and t_end is not None:
        lo, hi = flow.span
        slack = TIME_SLACK * max(1.0, abs(t_end - t_start))
        if lo > t_start + slack or hi < t_end - slack:
            refuse(f"its times span [{lo:g}, {hi:g}], the run [{t_start:g}, {t_end:g}] must lie inside them")
    return flow


def run_start(data: Mapping) -> float:
    """The start time of a resolved scene mapping's run: ``init.time`` of a table start, else 0."""
    init = data["init"]
    return float(init.get("time", 0.0)) if isinstance(init, Mapping) else 0.0


def check_given_flow(data: dict, origin: str, base_dir: Path | None = None) -> GivenFlowTable | None:
    """Resolve (relative to ``base_dir``, the scene file's folder) and check a scene mapping's
    ``model.given_flow`` against its run's time span; the resolved path is written back into
    ``data``. Returns the table, or None when the scene has none.

    That the field is given exactly when ``model.velocity`` is ``given`` is
    :func:`scene.checks.check_physics`'s.
    """
    given = data["model"].get("given_flow")
    if given is None:
        return None
    path = Path(given)
    if not path.is_absolute() and base_dir is not None:
        path = base_dir / path
    if path.is_dir():
        raise SceneError(origin, FIELD, f"'{path}' is a folder, not a flow table")
    if not path.is_file():
        raise SceneError(origin, FIELD, f"flow table '{path}' does not exist")
    data["model"]["given_flow"] = str(path)
    return read_given_flow(path, origin, run_start(data), float(data["t_end"]))
