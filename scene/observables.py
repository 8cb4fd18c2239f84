"""Observables of docs/model.md from depth profiles: the one implementation for the model and the DEM.

The model's result (:class:`continuum.solver.Result`) and the DEM binning
(:mod:`analysis.dem.observables`, :mod:`analysis.dem.tables`) both call these functions, so their
tables compare like for like. They live in the bottom package because ``continuum`` may
import nothing but ``scene``.

Profiles are given at cell (bin) centres ``y`` (d_s, from the base) with cell widths ``dy``
(uniform DEM bins, or the model's non-uniform finite volumes; inferred from the centres when
not given). The vectorised functions take any leading (time) axes, cells on the last axis.

Definitions (docs/model.md "Observables"):

- ``y_com,i = int y phi f_i dy / int phi f_i dy`` (NaN where the species is absent);
- ``v_avg = int phi v dy / int phi dy`` (mass average; same density for all species);
- ``phi_avg``: mean of ``phi`` over the cells whose centres lie in the bulk
  ``band <= y <= h - band``, weighted by ``dy``, with ``band = min(2 d_max, h / 4)``
  (:func:`scene.bulk_band`); a layer so thin that no centre lies there takes the cell nearest
  mid-height;
- ``h``, the free surface (:func:`layer_height`): the height above which ``phi`` stays below
  half its bulk value, linearly interpolated between cell centres; if ``phi`` never drops
  below half (a model profile, whose last cell ends at ``h``) it is the top edge of the last
  cell. The bulk value needs ``h`` and ``h`` needs the bulk value: a first estimate
  ``h0 = 2 int y phi dy / int phi dy`` (exact for uniform ``phi``) gives the bulk value used.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np


__all__ = ["BAND_DIAMETERS", "SURFACE_FRACTION", "bulk_band", "cell_widths", "layer_height", "phi_bulk",
           "phi_bulk_profiles", "profile_observables", "v_avg", "v_avg_profiles", "y_com", "y_com_profiles"]

#: phi_avg leaves out this many largest diameters next to base and surface (at most h/4)
BAND_DIAMETERS = 2.0


def bulk_band(diameters, h: float) -> float:
    """Band left out next to base and surface when averaging phi over the bulk: ``min(2 d_max, h/4)``.

    One definition for the model and the DEM (docs/model.md, observables), so that their phi_avg
    compare like for like.
    """
    return min(BAND_DIAMETERS * max(diameters), 0.25 * h)


#: Free surface: where phi falls to this fraction of its bulk value.
SURFACE_FRACTION = 0.5


def cell_widths(y: np.ndarray) -> np.ndarray:
    """Widths of cells from their centres (midpoints between centres; ends mirrored)."""
    y = np.asarray(y, float)
    if y.size == 1:
        return np.array([2.0 * y[0]])
    edges = np.concatenate([[y[0] - 0.5 * (y[1] - y[0])], 0.5 * (y[1:] + y[:-1]), [y[-1] + 0.5 * (y[-1] - y[-2])]])
    return np.diff(edges)


def _widths(y: np.ndarray, dy) -> np.ndarray:
    if dy is None:
        return cell_widths(y)
    return np.broadcast_to(np.asarray(dy, float), np.shape(y))


def _weighted_mean(values, weights):
    """``sum w x / sum w`` over the last axis; NaN where ``sum w <= 0``."""
    total = weights.sum(axis=-1)
    num = (weights * values).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, num / np.where(total > 0, total, 1.0), np.nan)


def y_com_profiles(y, phi_i, dy) -> np.ndarray:
    """Centre-of-mass heights of one species, ``(...)``, from ``phi_i = phi f_i`` on ``(..., M)`` cells."""
    y = np.asarray(y, float)
    return _weighted_mean(y, np.nan_to_num(np.asarray(phi_i, float)) * dy)


def v_avg_profiles(phi, v, dy) -> np.ndarray:
    """Mass-weighted (phi-weighted) depth average of the streamwise velocity, ``(...)``."""
    return _weighted_mean(np.nan_to_num(np.asarray(v, float)), np.nan_to_num(np.asarray(phi, float)) * dy)


def phi_bulk_profiles(y, phi, h, band, dy) -> np.ndarray:
    """Mean ``phi`` over the cells with centres in ``[band, h - band]`` (``h``, ``band``: ``(...)``), ``(...)``.

    A profile with no centre in the bulk takes the cell nearest ``h/2``.
    """
    y = np.asarray(y, float)
    phi = np.asarray(phi, float)
    y, phi = np.broadcast_arrays(y, phi)
    h = np.asarray(h, float)[..., None]
    band = np.asarray(band, float)[..., None]
    sel = (y >= band) & (y <= h - band) & np.isfinite(phi)
    empty = ~sel.any(axis=-1)
    if np.any(empty):  # very thin layer: the middle cell
        middle = np.argmin(np.abs(y - 0.5 * h), axis=-1)
        fallback = np.arange(y.shape[-1]) == middle[..., None]
        sel = np.where(empty[..., None], fallback, sel)
    w = np.broadcast_to(dy, y.shape) * sel
    return (np.where(sel, phi, 0.0) * w).sum(axis=-1) / w.sum(axis=-1)


def y_com(y: np.ndarray, phi_i: np.ndarray, dy=None) -> float:
    """Centre of mass height of one species from its solid fraction ``phi_i = phi f_i``."""
    return float(y_com_profiles(y, phi_i, _widths(y, dy)))


def v_avg(y: np.ndarray, phi: np.ndarray, v: np.ndarray, dy=None) -> float:
    """Mass-weighted (phi-weighted) depth average of the streamwise velocity."""
    return float(v_avg_profiles(phi, v, _widths(y, dy)))


def phi_bulk(y: np.ndarray, phi: np.ndarray, h: float, band: float, dy=None) -> float:
    """Mean of ``phi`` over cells whose centres lie in ``[band, h - band]`` (thin layer: the middle cell)."""
    return float(phi_bulk_profiles(y, phi, h, band, _widths(y, dy)))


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
                        diameters: Sequence[float], dy=None, h: float | None = None) -> dict[str, float]:
    """``h, v_avg, phi_avg, y_com_<species>`` from one profile (DEM or model alike).

    ``f`` maps species names to ``f_i(y)``; ``diameters`` are those of all species (d_s).
    ``h``: the layer height when known (a model profile); else :func:`layer_height`.
    """
    y = np.asarray(y, float)
    phi = np.asarray(phi, float)
    w = _widths(y, dy)
    h = layer_height(y, phi, diameters, dy=w) if h is None else float(h)
    out = {"h": h, "v_avg": v_avg(y, phi, v, dy=w),
           "phi_avg": phi_bulk(y, phi, h, bulk_band(diameters, h), dy=w)}
    for name, fi in f.items():
        out[f"y_com_{name}"] = y_com(y, phi * np.asarray(fi, float), dy=w)
    return out
