"""Observables of MODEL.md computed from depth profiles, the same way for DEM and model.

All functions take profiles at cell (bin) centres ``y`` (d_s, measured from the base), with
cell widths ``dy`` (uniform DEM bins, or the model's non-uniform finite volumes; when not
given they are inferred from the centres), and return plain numbers or arrays.

Definitions (MODEL.md "Observables"):

- ``y_com,i = int y phi f_i dy / int phi f_i dy``
- ``v_avg = int phi v dy / int phi dy`` (mass average; same density for all species)
- ``phi_avg``: mean of ``phi`` over the bulk ``band <= y <= h - band``, weighted by ``dy``,
  with ``band = min(2 d_max, h / 4)`` (:func:`bulk_band`): two largest diameters leave out
  the layering next to the bumpy base and the dilute surface layer, and at least half of
  the layer is always kept.
- ``h``, the free surface (:func:`layer_height`): the height above which ``phi`` stays below
  half its bulk value, linearly interpolated between cell centres; if ``phi`` never drops
  below half (a model profile, whose last cell ends at ``h``) it is the top edge of the
  last cell. The bulk value needs ``h`` and ``h`` needs the bulk value: a first estimate
  ``h0 = 2 int y phi dy / int phi dy`` (exact for uniform ``phi``) gives the bulk value used.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

# the bulk band of phi_avg is defined once, below both model and DEM
from scene import BAND_DIAMETERS, bulk_band  # noqa: F401

#: Free surface: where phi falls to this fraction of its bulk value.
SURFACE_FRACTION = 0.5


def cell_widths(y: np.ndarray) -> np.ndarray:
    """Widths of cells from their centres (midpoints between centres; ends mirrored)."""
    y = np.asarray(y, float)
    if y.size == 1:
        return np.array([2.0 * y[0]])
    edges = np.concatenate([[y[0] - 0.5 * (y[1] - y[0])], 0.5 * (y[1:] + y[:-1]), [y[-1] + 0.5 * (y[-1] - y[-2])]])
    return np.diff(edges)


def _widths(y: np.ndarray, dy: np.ndarray | float | None) -> np.ndarray:
    if dy is None:
        return cell_widths(y)
    return np.broadcast_to(np.asarray(dy, float), np.shape(y))


def y_com(y: np.ndarray, phi_i: np.ndarray, dy=None) -> float:
    """Centre of mass height of one species from its solid fraction ``phi_i = phi f_i``."""
    w = np.nan_to_num(phi_i) * _widths(y, dy)
    total = w.sum()
    return float((w * y).sum() / total) if total > 0 else float("nan")


def v_avg(y: np.ndarray, phi: np.ndarray, v: np.ndarray, dy=None) -> float:
    """Mass-weighted (phi-weighted) depth average of the streamwise velocity."""
    w = np.nan_to_num(phi) * _widths(y, dy)
    total = w.sum()
    return float((w * np.nan_to_num(v)).sum() / total) if total > 0 else float("nan")


def phi_bulk(y: np.ndarray, phi: np.ndarray, h: float, band: float, dy=None) -> float:
    """Mean of ``phi`` over cells whose centres lie in ``[band, h - band]``."""
    w = _widths(y, dy)
    sel = (y >= band) & (y <= h - band) & np.isfinite(phi)
    if not sel.any():  # very thin layer: the middle cell
        sel = np.zeros_like(sel)
        sel[np.argmin(np.abs(y - 0.5 * h))] = True
    return float(np.average(phi[sel], weights=w[sel]))


def layer_height(y: np.ndarray, phi: np.ndarray, diameters: Sequence[float], dy=None,
                 fraction: float = SURFACE_FRACTION) -> float:
    """Free-surface height: where ``phi`` falls to ``fraction`` of its bulk value (see module doc)."""
    y = np.asarray(y, float)
    phi = np.nan_to_num(np.asarray(phi, float))
    w = _widths(y, dy)
    mass = (phi * w).sum()
    if mass <= 0:
        return 0.0
    h0 = 2.0 * (phi * w * y).sum() / mass
    ref = phi_bulk(y, phi, h0, bulk_band(diameters, h0), dy=w)
    level = fraction * ref
    above = np.flatnonzero(phi >= level)
    j = int(above[-1])
    if j == y.size - 1:
        return float(y[j] + 0.5 * w[j])
    # linear interpolation between the centres j (>= level) and j + 1 (< level)
    return float(y[j] + (y[j + 1] - y[j]) * (phi[j] - level) / (phi[j] - phi[j + 1]))


def profile_observables(y: np.ndarray, phi: np.ndarray, v: np.ndarray, f: Mapping[str, np.ndarray],
                        diameters: Sequence[float], dy=None) -> dict[str, float]:
    """``h, v_avg, phi_avg, y_com_<species>`` from one profile (DEM or model alike).

    ``f`` maps species names to ``f_i(y)``; ``diameters`` are those of all species (d_s).
    """
    y = np.asarray(y, float)
    phi = np.asarray(phi, float)
    w = _widths(y, dy)
    h = layer_height(y, phi, diameters, dy=w)
    out = {"h": h, "v_avg": v_avg(y, phi, v, dy=w),
           "phi_avg": phi_bulk(y, phi, h, bulk_band(diameters, h), dy=w)}
    for name, fi in f.items():
        out[f"y_com_{name}"] = y_com(y, phi * np.asarray(fi, float), dy=w)
    return out
