"""Exact sphere volumes in horizontal slabs (bins normal to the base).

The volume of a sphere of radius ``r`` below a plane at height ``u`` above its centre is the
spherical cap

    V(u) = pi (r + s)^2 (2 r - s) / 3,   s = clip(u, -r, r),

so the part between two planes ``a < b`` is ``V(b - y) - V(a - y)`` exactly. A sphere of
radius ``r`` touches at most ``ceil(2 r / w) + 1`` bins of width ``w``; the binning loops over
that handful of offsets (per species, since each species has its own radius) and adds the
pieces with ``np.bincount``. Volumes below the first edge and above the last are kept in two
overflow entries, so nothing is lost silently.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np


def cap_volume(u: np.ndarray, r: np.ndarray | float) -> np.ndarray:
    """Volume of a sphere of radius ``r`` lying below a plane ``u`` above its centre."""
    s = np.clip(u, -r, r)
    return (np.pi / 3.0) * (r + s) ** 2 * (2.0 * r - s)


def slab_volume(y: np.ndarray, r: np.ndarray | float, a: np.ndarray | float, b: np.ndarray | float) -> np.ndarray:
    """Volume of spheres (centre height ``y``, radius ``r``) between the planes ``a < b``."""
    return cap_volume(np.asarray(b) - y, r) - cap_volume(np.asarray(a) - y, r)


@dataclasses.dataclass(frozen=True)
class Bins:
    """Uniform bins ``[y0 + k w, y0 + (k + 1) w)``, ``k = 0 .. n - 1`` (lengths in d_s)."""

    y0: float
    width: float
    n: int

    @classmethod
    def covering(cls, top: float, width: float, y0: float = 0.0) -> "Bins":
        """Bins of ``width`` from ``y0`` up to at least ``top``."""
        if not width > 0:
            raise ValueError(f"bin width must be positive, got {width}")
        return cls(float(y0), float(width), max(1, int(math.ceil((top - y0) / width - 1e-9))))

    @property
    def edges(self) -> np.ndarray:
        return self.y0 + self.width * np.arange(self.n + 1)

    @property
    def centres(self) -> np.ndarray:
        return self.y0 + self.width * (np.arange(self.n) + 0.5)


def slab_pieces(y: np.ndarray, radius: np.ndarray, bins: Bins) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every (sphere, bin) overlap: the sphere's index, the bin's column and the exact volume.

    Parameters
    ----------
    y, radius : ndarray, shape (n,)
        Sphere centre heights and radii (d_s).
    bins : Bins

    Returns
    -------
    atom : ndarray of int
        Index of the sphere (into ``y``) of each piece.
    column : ndarray of int
        ``1 + k`` for bin ``k``; 0 below the first edge, ``bins.n + 1`` above the last.
    volume : ndarray
        Volume of the sphere in that column; a sphere's pieces add up to its volume.
    """
    y, radius = np.asarray(y, float), np.asarray(radius, float)
    # number of bins a sphere can touch; spheres are handled in classes of equal count
    n_touch = np.ceil(2.0 * radius / bins.width).astype(np.int64) + 1
    counts = np.bincount(n_touch) if n_touch.size else np.zeros(0, np.int64)
    atoms, columns, pieces = [], [], []
    for n_off in np.flatnonzero(counts):
        sel = np.flatnonzero(n_touch == n_off)
        yc, rc = y[sel], radius[sel]
        lo = np.floor((yc - rc - bins.y0) / bins.width).astype(np.int64)
        cum_prev = 0.0
        for k in range(int(n_off)):
            # volume below the top edge of the k-th bin touched; the last edge lies above
            # the sphere, so the pieces add up to the whole sphere
            cum = cap_volume(bins.y0 + (lo + k + 1) * bins.width - yc, rc)
            atoms.append(sel)
            columns.append(np.clip(lo + k, -1, bins.n) + 1)
            pieces.append(cum - cum_prev)
            cum_prev = cum
    if not atoms:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(atoms), np.concatenate(columns), np.concatenate(pieces)


def slab_volumes(y: np.ndarray, radius: np.ndarray, channel: np.ndarray, n_channels: int, bins: Bins,
                 weights: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    """Solid volume of each channel (e.g. species) in each bin, exactly; optionally a weighted sum.

    Parameters
    ----------
    y, radius : ndarray, shape (n,)
        Sphere centre heights and radii (d_s).
    channel : ndarray of int, shape (n,)
        Output row of each sphere in ``0 .. n_channels - 1`` (species, or species x spanwise
        slice); negative: the sphere is left out (e.g. the frozen base).
    bins : Bins
    weights : ndarray, shape (n,), optional
        A per-sphere quantity (e.g. streamwise velocity); its volume-weighted sum per bin and
        channel is returned as the second result.

    Returns
    -------
    volume : ndarray, shape (n_channels, bins.n + 2)
        ``volume[c, 1 + k]`` is the volume of channel ``c`` in bin ``k``; column 0 holds what
        lies below the first edge, column ``-1`` what lies above the last.
    weighted : ndarray, same shape, or None
        Sum over spheres of (volume in bin) x weight.
    """
    nb = bins.n + 2
    size = n_channels * nb
    keep = channel >= 0
    y, radius, channel = y[keep], radius[keep], channel[keep].astype(np.int64)
    atom, column, piece = slab_pieces(y, radius, bins)
    idx = channel[atom] * nb + column
    volume = np.bincount(idx, weights=piece, minlength=size)
    weighted = None
    if weights is not None:
        weighted = np.bincount(idx, weights=piece * weights[keep][atom], minlength=size)
    shape = (n_channels, nb)
    return volume.reshape(shape), None if weighted is None else weighted.reshape(shape)


def window_frames(times: np.ndarray, t: float, window: float) -> np.ndarray:
    """Indices of the frames averaged for a profile at ``t``; empty if none.

    The frames within ``window / 2`` of ``t``, the half-window shrunk at the run's ends so
    that the window stays centred on ``t`` (:mod:`analysis.dem.tables`); frames sparser
    than the window give the nearest one, if it lies within the window.
    """
    tol = 1e-9 * max(1.0, abs(t))
    if len(times) == 0 or t < times[0] - tol or t > times[-1] + tol:
        return np.array([], int)
    half = min(0.5 * window, t - times[0], times[-1] - t)
    sel = np.flatnonzero(np.abs(times - t) <= max(half, 0.0) + tol)
    if sel.size == 0:  # frames sparser than the window: the nearest one, if within the window
        k = int(np.argmin(np.abs(times - t)))
        sel = np.array([k]) if abs(times[k] - t) <= 0.5 * window + tol else sel
    return sel
