"""Spanwise-resolved fields: profiles in z-slices, f_i(y, z) maps, and their z-variation.

For large-near-base starts at large size ratio (tern-3-lnb) the paper shows bands across
the span (a Rayleigh-Taylor-like instability) that a 1D model cannot hold. Here each frame
is binned in (z, y) cells: the volume in ``y`` is exact (spherical caps, as for the depth
profiles); in ``z`` a sphere counts in the slice holding its centre (periodic), which is
exact for slices much wider than a particle and good to about ``d / slice width``
otherwise.

Two grids per frame:

- slices: ``n_slices`` equal z-slices (the paper: 20 d_s slices of a 100 d_s box) on the
  depth bins; written as ``spanwise_profiles.csv`` (``t, z, y, phi, f_<species>``).
- map: cells ``map_dz x map_dy`` (default ``2 d_max x d_max``); written as
  ``spanwise_map.csv`` (same columns) at the profile times.

Both are averaged over the same time window as the depth profiles. The z-variation scalar
(timeseries columns ``zvar_<species>`` and ``zvar``), from the map of every frame:

    zvar_i(t)^2 = sum_cells V_c (f_i,c - F_i(y_c))^2 / sum_cells V_c,
    zvar(t)     = sqrt(mean_i zvar_i^2),

with ``V_c`` the solid volume of a cell and ``F_i(y)`` the species fraction of the whole
row at that height. It is 0 for a laterally uniform state; finite particle numbers give it
a noise floor of roughly ``sqrt(f (1 - f) v_p / V_c)`` (v_p a particle volume), which the
well-mixed start shows.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from .binning import Bins, slab_volumes, window_frames


@dataclasses.dataclass(frozen=True)
class SpanwiseSpec:
    """Spanwise grids: ``n_slices`` for slice profiles; map cells (d_s; None: defaults)."""

    n_slices: int = 5
    map_dz: float | None = None
    map_dy: float | None = None


def z_index(z: np.ndarray, z_lo: float, lz: float, n: int) -> np.ndarray:
    """Index of the periodic z-slice (of ``n`` over ``[z_lo, z_lo + lz)``) holding each centre."""
    return np.floor(((z - z_lo) / lz % 1.0) * n).astype(np.int64) % n


def binned_yz(y, r, z, group, n_species: int, ybins: Bins, z_lo: float, lz: float, nz: int) -> np.ndarray:
    """Solid volume per species, z-slice and y-bin of one frame, shape (species, nz, ybins.n)."""
    zk = z_index(z, z_lo, lz, nz)
    channel = np.where(group >= 0, group * nz + zk, -1)
    vol, _ = slab_volumes(y, r, channel, n_species * nz, ybins)
    return vol[:, 1:-1].reshape(n_species, nz, ybins.n)


def zvar(volume: np.ndarray) -> np.ndarray:
    """z-variation of each species (see module doc) from a (species, nz, ny) volume grid."""
    cell = volume.sum(axis=0)                      # (nz, ny)
    row = volume.sum(axis=1)                       # (species, ny)
    row_total = row.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        f_cell = np.where(cell > 0, volume / cell, 0.0)
        f_row = np.where(row_total > 0, row / row_total, 0.0)
    dev = (f_cell - f_row[:, None, :]) ** 2
    total = cell.sum()
    return np.sqrt((dev * cell).sum(axis=(1, 2)) / total) if total > 0 else np.full(volume.shape[0], np.nan)


class SpanAccumulator:
    """Collects the spanwise grids of every frame of a run (used by :func:`analysis.dem.tables.bin_run`)."""

    def __init__(self, spec: SpanwiseSpec, n_species: int, bins: Bins, box: np.ndarray,
                 diameters: Sequence[float]):
        self.spec, self.n_species, self.bins = spec, n_species, bins
        self.lx = float(box[0, 1] - box[0, 0])
        self.z_lo, self.lz = float(box[2, 0]), float(box[2, 1] - box[2, 0])
        dmax = max(diameters)
        dz = spec.map_dz or 2.0 * dmax
        self.nz_map = max(2, int(round(self.lz / dz)))
        self.map_bins = Bins.covering(bins.y0 + bins.n * bins.width, spec.map_dy or dmax, bins.y0)
        self.slices, self.maps = [], []

    def add(self, y, r, z, group) -> None:
        self.slices.append(binned_yz(y, r, z, group, self.n_species, self.bins, self.z_lo, self.lz,
                                     self.spec.n_slices))
        self.maps.append(binned_yz(y, r, z, group, self.n_species, self.map_bins, self.z_lo, self.lz,
                                   self.nz_map))

    def result(self, times: np.ndarray) -> "SpanResult":
        return SpanResult(times, np.array(self.slices), np.array(self.maps), self.bins, self.map_bins,
                          self.z_lo, self.lz, self.lx)


@dataclasses.dataclass
class SpanResult:
    """Spanwise grids of all frames: ``slices[k, s, iz, iy]``, ``maps[k, s, iz, iy]`` (volumes)."""

    times: np.ndarray
    slices: np.ndarray
    maps: np.ndarray
    bins: Bins
    map_bins: Bins
    z_lo: float
    lz: float
    lx: float = 0.0

    def zvar_columns(self, species: Sequence[str]) -> dict[str, np.ndarray]:
        values = np.array([zvar(m) for m in self.maps])        # (frames, species)
        out = {f"zvar_{s}": values[:, i] for i, s in enumerate(species)}
        out["zvar"] = np.sqrt(np.nanmean(values ** 2, axis=1))
        return out

    def table(self, grid: str, times: Sequence[float], window: float, species: Sequence[str],
              cell_area: float | None = None) -> pd.DataFrame:
        """Window-averaged ``t, z, y, phi, f_<species>`` of the ``"slices"`` or ``"map"`` grid.

        ``cell_area`` (d_s^2, default ``Lx dz``) is the base area of a cell.
        """
        data, ybins = (self.slices, self.bins) if grid == "slices" else (self.maps, self.map_bins)
        nz = data.shape[2]
        dz = self.lz / nz
        area = cell_area if cell_area is not None else (self.lx * dz)
        zc = self.z_lo + dz * (np.arange(nz) + 0.5)
        rows = []
        for t in times:
            sel = window_frames(self.times, t, window)
            if sel.size == 0:
                continue
            vol = data[sel].mean(axis=0)            # (species, nz, ny)
            filled = np.flatnonzero(vol.sum(axis=(0, 1)) > 0)
            if filled.size == 0:
                continue
            vol = vol[:, :, :filled[-1] + 1]        # up to the highest row holding material
            total = vol.sum(axis=0)
            tt = float(t) if sel.size > 1 else float(self.times[sel[0]])
            Z, Y = np.meshgrid(zc, ybins.centres[:vol.shape[2]], indexing="ij")
            table = {"t": np.full(Z.size, tt), "z": Z.ravel(), "y": Y.ravel(),
                     "phi": (total / (area * ybins.width)).ravel()}
            with np.errstate(invalid="ignore", divide="ignore"):
                for i, s in enumerate(species):
                    table[f"f_{s}"] = np.where(total > 0, vol[i] / total, np.nan).ravel()
            rows.append(pd.DataFrame(table))
        return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()

    def write(self, out_dir: Path, times: Sequence[float], window: float, species: Sequence[str]) -> None:
        self.table("slices", times, window, species).to_csv(Path(out_dir) / "spanwise_profiles.csv", index=False)
        self.table("map", times, window, species).to_csv(Path(out_dir) / "spanwise_map.csv", index=False)
