"""A DEM run directory -> ``timeseries.csv`` and ``profiles.csv`` (the continuum's columns).

A run directory (docs/INTERFACES.md) holds ``dem.json`` and ``dump/flow.<timestep>[.gz]``. Every
frame after the tilt is binned once (:func:`bin_run`): exact solid volume per species and
bin (frozen base left out, ``y`` from the base surface), the volume-weighted streamwise
velocity, and exact particle sums for the centres of mass. From these:

- ``timeseries.csv``, one row per frame: ``t, h, v_avg, phi_avg, y_com_<species>`` and the
  extras ``solid_depth`` (flowing solid volume per base area, d_s) and ``n_flowing``
  (and ``zvar``, ``zvar_<species>`` with spanwise analysis, see :mod:`analysis.dem.spanwise`).
  ``y_com`` and ``v_avg`` are exact particle sums (a sphere's centroid is its centre);
  ``h`` and ``phi_avg`` come from the frame's profile (:mod:`analysis.dem.observables`).
- ``profiles.csv``, at the scene's profile times: frames within the averaging window
  centred on the requested time are averaged (solid volumes, and momentum for ``v``).
  The window is ``dem.sampling.average_window`` wide, shrunk symmetrically near the ends
  of the run so that its centre, the ``t`` column, stays the requested time (at ``t = 0``
  this is the frame at the tilt alone). Columns ``t, y, phi, v, f_<species>, phi_<species>,
  n_frames``; bins from the base up to the highest bin holding material; ``f`` and ``v``
  are empty where a bin holds none.

Several seeds: each seed's tables, then mean columns under the plain names and the sample
standard deviation over seeds as ``<column>_sd`` (with ``n_seeds``), rows matched on time
(and ``y``).

No run is trusted blindly (:mod:`analysis.dem.runs`): an unfinished run, a gap or duplicate in
the frame sequence, a frame whose atom set differs from the deck's, seeds of different decks
or a deck of another scene are refused with a :class:`~analysis.dem.runs.RunError` before any
table is written; with ``Settings.skip_damaged`` such runs are left out instead and named,
with the reason, under ``skipped_runs`` in ``dem_analysis.json``.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from scene import WELL_MIXED, SceneError
from scene.defaults import schema_default
from scene.dump import dump_step, iter_run_frames
from scene.solids import solid_depth, sphere_volume

from . import observables as obs
from .binning import Bins, slab_volumes, window_frames
from .runs import (FRAME_CHECK_COLUMNS, ExpectedDeck, FrameChecker, RunError, RunInfo, check_complete, check_same_deck, check_scene,
                   checked_dump_files)
from .spanwise import SpanAccumulator, SpanwiseSpec

@dataclasses.dataclass
class RunBins:
    """Per-frame binned data of one run.

    ``volume[k, s, b]``: solid volume of species ``s`` in bin ``b`` at frame ``k``;
    ``momentum[k, b]``: sum of volume x vx in the bin; ``ycom[k, s]`` and ``vavg[k]``: exact
    particle sums; ``area``: base area ``Lx Lz``. ``span`` holds spanwise data, if asked.
    """

    info: RunInfo
    species: tuple[str, ...]
    diameters: tuple[float, ...]
    bins: Bins
    area: float
    times: np.ndarray
    volume: np.ndarray
    momentum: np.ndarray
    ycom: np.ndarray
    vavg: np.ndarray
    n_flowing: np.ndarray
    lz: float = 0.0
    span: object | None = None

    def phi(self) -> np.ndarray:
        """Solid fraction per frame, species and bin, shape (frames, species, bins)."""
        return self.volume / (self.area * self.bins.width)


def bin_run(run_dir: str | Path, bin_width: float, species: Sequence[str] | None = None,
            spanwise=None) -> RunBins:
    """Bin every frame after the tilt of one run, after checking that the run may be used.

    Parameters
    ----------
    run_dir : path
        Run directory with ``dem.json`` and ``dump/``.
    bin_width : float
        Depth bin width (d_s); bins start at the base surface (``y = 0``).
    species : sequence of str, optional
        Species order of the output (default: dem.json's).
    spanwise : analysis.dem.spanwise.SpanwiseSpec, optional
        Also accumulate (y, z) fields.

    Raises
    ------
    RunError
        The run is unfinished, its frame sequence has a gap or a duplicate, or a frame's atom
        set is not the deck's (:mod:`analysis.dem.runs`); a damaged dump raises its ``DumpError``.
    """
    info = RunInfo.read(run_dir)
    check_complete(info)
    order = tuple(species or info.species)
    if sorted(order) != sorted(info.species):
        raise RunError(info.meta_path, "species", f"{list(info.species)} but the scene has {list(order)}")
    diameters = tuple(info.diameters[info.species.index(n)] for n in order)
    lut = info.type_map(order)
    files = checked_dump_files(info)
    check_frame = FrameChecker(info, files)
    times, volumes, moms, ycoms, vavgs, nflow = [], [], [], [], [], []
    bins = area = lz = None
    acc = None
    n_s = len(order)
    # every frame is read whole: the frame checks need ids, radii and positions (FrameChecker)
    for frame in iter_run_frames(files, FRAME_CHECK_COLUMNS):
        check_frame(frame)
        t = float(info.time(frame.timestep))
        typ = frame["type"].astype(np.int64)
        group = lut[typ]
        r = frame["radius"]
        y = frame["y"] - info.base_surface_y
        vx = frame["vx"]
        if bins is None:
            top = frame.box[1, 1] - info.base_surface_y
            bins = Bins.covering(top, bin_width)
            lengths = frame.lengths
            area, lz = float(lengths[0] * lengths[2]), float(lengths[2])
            if spanwise is not None:
                acc = SpanAccumulator(spanwise, n_s, bins, frame.box, diameters)
        vol, mom = slab_volumes(y, r, group, n_s, bins, vx)
        pv = sphere_volume(2.0 * r)
        flowing = group >= 0
        g, pv, yf, vf = group[flowing], pv[flowing], y[flowing], vx[flowing]
        sv = np.bincount(g, weights=pv, minlength=n_s)
        with np.errstate(invalid="ignore", divide="ignore"):
            ycoms.append(np.bincount(g, weights=pv * yf, minlength=n_s) / sv)
        vavgs.append(float((pv * vf).sum() / pv.sum()) if pv.size else float("nan"))
        nflow.append(int(flowing.sum()))
        times.append(t)
        volumes.append(vol[:, 1:-1])
        moms.append(mom[:, 1:-1].sum(axis=0))
        if acc is not None:
            acc.add(y, r, frame["z"], group)
    check_frame.finish()
    run = RunBins(info, order, diameters, bins, area, np.array(times), np.array(volumes), np.array(moms),
                  np.array(ycoms), np.array(vavgs), np.array(nflow), lz)
    if acc is not None:
        run.span = acc.result(run.times)
    return run


# ----------------------------------------------------------------------------------------
# tables
# ----------------------------------------------------------------------------------------
def timeseries_table(run: RunBins) -> pd.DataFrame:
    """One row per frame: ``t, h, v_avg, phi_avg, y_com_<species>, solid_depth, n_flowing``."""
    phi = run.phi().sum(axis=1)
    y, w = run.bins.centres, run.bins.width
    rows = []
    for k, t in enumerate(run.times):
        h = obs.layer_height(y, phi[k], run.diameters, dy=w)
        row = {"t": t, "h": h, "v_avg": run.vavg[k],
               "phi_avg": obs.phi_bulk(y, phi[k], h, obs.bulk_band(run.diameters, h), dy=w)}
        row.update({f"y_com_{s}": run.ycom[k, i] for i, s in enumerate(run.species)})
        row["solid_depth"] = solid_depth(run.volume[k].sum(), run.area)
        row["n_flowing"] = run.n_flowing[k]
        rows.append(row)
    table = pd.DataFrame(rows)
    if run.span is not None:
        for col, values in run.span.zvar_columns(run.species).items():
            table[col] = values
    return table


def profiles_table(run: RunBins, times: Sequence[float], window: float) -> pd.DataFrame:
    """Window-averaged profiles at ``times``: ``t, y, phi, v, f_<sp>, phi_<sp>, n_frames``."""
    out = []
    y = run.bins.centres
    for t in times:
        sel = window_frames(run.times, t, window)
        if sel.size == 0:
            continue
        vol = run.volume[sel].mean(axis=0)           # (species, bins)
        mom = run.momentum[sel].mean(axis=0)
        total = vol.sum(axis=0)
        filled = np.flatnonzero(total > 0)
        if filled.size == 0:
            continue
        nb = filled[-1] + 1
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.where(total > 0, vol / total, np.nan)
            v = np.where(total > 0, mom / total, np.nan)
        # the window is centred on t; only a lone nearest frame (sparse dumps) has its own time
        t_centre = float(t) if sel.size > 1 else float(run.times[sel[0]])
        table = {"t": np.full(nb, t_centre), "y": y[:nb], "phi": total[:nb] / (run.area * run.bins.width),
                 "v": v[:nb]}
        for i, s in enumerate(run.species):
            table[f"f_{s}"] = f[i, :nb]
        for i, s in enumerate(run.species):
            table[f"phi_{s}"] = vol[i, :nb] / (run.area * run.bins.width)
        table["n_frames"] = np.full(nb, sel.size)
        out.append(pd.DataFrame(table))
    if not out:
        return pd.DataFrame(columns=["t", "y", "phi", "v", *[f"f_{s}" for s in run.species]])
    return pd.concat(out, ignore_index=True)


#: the columns of a flow table (:func:`flow_table`): what the kinematic model reads
FLOW_COLUMNS = ("t", "y", "phi", "v", "h")


def flow_table(run: RunBins, window: float) -> pd.DataFrame:
    """The flow at every frame: ``t, y, phi, v, h``, the profiles averaged over ``window``
    around each frame (:func:`profiles_table`) and ``h`` the layer height of that averaged phi
    (:func:`analysis.dem.observables.layer_height`). The model driven by the DEM's own flow
    (``model.velocity: given``) reads it."""
    prof = profiles_table(run, run.times, window)
    if prof.empty:
        return pd.DataFrame(columns=list(FLOW_COLUMNS))
    blocks = []
    for t, block in prof.groupby("t", sort=True):
        h = obs.layer_height(block["y"].to_numpy(), block["phi"].to_numpy(), run.diameters, dy=run.bins.width)
        blocks.append(block[["t", "y", "phi", "v"]].assign(h=h))
    return pd.concat(blocks, ignore_index=True)


def combine_seeds(tables: Sequence[pd.DataFrame], keys: Sequence[str]) -> pd.DataFrame:
    """Mean over seeds under the plain column names, sample sd as ``<col>_sd``, and ``n_seeds``.

    Rows are matched on ``keys`` (rounded to 1e-6); a row missing from some seed averages
    the seeds that have it.
    """
    if len(tables) == 1:
        out = tables[0].copy()
        out["n_seeds"] = 1
        return out
    stacked = pd.concat([t.assign(_seed=k) for k, t in enumerate(tables)], ignore_index=True)
    stacked = stacked.drop(columns=[c for c in ("seed",) if c in stacked])
    for key in keys:
        stacked[key] = stacked[key].round(6)
    values = [c for c in stacked.columns if c not in (*keys, "_seed")]
    grouped = stacked.groupby(list(keys), sort=True)
    mean = grouped[values].mean()
    sd = grouped[values].std(ddof=1).add_suffix("_sd")
    count = grouped["_seed"].nunique().rename("n_seeds")
    return pd.concat([mean, sd, count], axis=1).reset_index()


def _sampling_default(name: str):
    return dataclasses.field(default_factory=lambda: float(schema_default(f"dem.sampling.{name}")))


@dataclasses.dataclass(frozen=True)
class Settings:
    """How a run is analysed (from the scene, or given directly).

    ``bin_width`` and ``window`` default to the schema's ``dem.sampling.bin_width`` and
    ``average_window``. ``expected``: the deck the scene implies (runs of another deck are
    refused); ``skip_damaged``: leave damaged runs out (named in ``dem_analysis.json``)
    instead of refusing the case. ``well_mixed_profile``: profiles at the seed mean's well-mixed
    point too (:func:`well_mixed_time`), where a model restart (``dem.restart_model_at:
    well_mixed``) takes its state.
    """

    bin_width: float = _sampling_default("bin_width")
    window: float = _sampling_default("average_window")
    profile_times: tuple[float, ...] = ()
    species: tuple[str, ...] | None = None
    spanwise: SpanwiseSpec | None = None
    label: str = ""
    expected: ExpectedDeck | None = None
    skip_damaged: bool = False
    well_mixed_profile: bool = False

    @classmethod
    def from_scene(cls, scene, spanwise=None, skip_damaged: bool = False) -> "Settings":
        """The settings of a DEM scene at the variant that ran."""
        if not scene.has_dem:
            raise RunError(scene.origin, "dem", "a model-only scene has no DEM runs to analyse")
        sampling = scene.dem["sampling"]
        return cls(bin_width=float(sampling["bin_width"]), window=float(sampling["average_window"]),
                   profile_times=tuple(scene.profile_times()), species=tuple(scene.species_names),
                   spanwise=spanwise, label=f"{scene.name} ({scene.variant or 'scene'} variant)",
                   expected=ExpectedDeck.from_scene(scene), skip_damaged=skip_damaged,
                   well_mixed_profile=scene.dem["restart_model_at"] == WELL_MIXED)


def analyse_run(run_dir: str | Path, settings: Settings) -> tuple[RunBins, pd.DataFrame, pd.DataFrame]:
    """One run (checked, see :func:`bin_run`): its binned frames, timeseries and profiles tables."""
    run = bin_run(run_dir, settings.bin_width, settings.species, settings.spanwise)
    times = settings.profile_times or tuple(np.linspace(0, run.times[-1], 6))
    return run, timeseries_table(run), profiles_table(run, times, settings.window)


def _usable_runs(run_dirs: Sequence[str | Path], settings: Settings) -> tuple[list[Path], list[dict]]:
    """The runs that pass the checks made before binning, and the skipped ones with reasons.

    Checks ``dem.json`` (complete), the frame sequence, the deck against the scene's and
    against the first usable seed's. Without ``skip_damaged`` the first failure is raised.
    """
    usable, skipped, reference = [], [], None
    for run_dir in map(Path, run_dirs):
        try:
            info = RunInfo.read(run_dir)
            check_complete(info)
            if settings.expected is not None:
                check_scene(info, settings.expected)
            if reference is not None:
                check_same_deck(reference, info)
            checked_dump_files(info)
        except RunError as exc:
            if not settings.skip_damaged:
                raise
            skipped.append({"run": str(run_dir), "reason": str(exc)})
            continue
        reference = reference or info
        usable.append(run_dir)
    return usable, skipped


def analyse_runs(run_dirs: Sequence[str | Path], settings: Settings, out_dir: str | Path) -> dict:
    """Analyse the seeds of one case and write the tables to ``out_dir``.

    Every run is checked and binned before anything is written (a refused case leaves
    ``out_dir`` as it was). Writes ``timeseries.csv`` and ``profiles.csv`` (means, and
    ``_sd`` columns when there are several seeds), ``flow.csv`` (the seed mean of each frame's
    window-averaged ``phi``, ``v`` and ``h``: :func:`flow_table`), per seed
    ``seeds/<seed>/{timeseries,profiles}.csv`` (several seeds only), spanwise tables per seed
    (see :mod:`analysis.dem.spanwise`) and ``dem_analysis.json`` describing what was done
    (``skipped_runs``: runs left out by ``settings.skip_damaged``, with the reason). Returns
    that description.

    Raises
    ------
    RunError, scene.dump.DumpError
        A damaged run (without ``skip_damaged``), or no usable run at all.
    """
    usable, skipped = _usable_runs(run_dirs, settings)
    analysed = []
    for run_dir in usable:
        try:
            analysed.append(analyse_run(run_dir, settings))
        except RunError as exc:     # DumpError too: damage found while streaming the frames
            if not settings.skip_damaged:
                raise
            skipped.append({"run": str(run_dir), "reason": str(exc)})
    if not analysed:
        raise RunError(Path(run_dirs[0]) / "dem.json", "runs",
                       "no usable run: " + "; ".join(s["reason"] for s in skipped))
    for s in skipped:
        print(f"warning: skipped damaged run {s['reason']}", file=sys.stderr)
    well_mixed = None
    if settings.well_mixed_profile:
        try:
            well_mixed = well_mixed_time(combine_seeds([ts for _, ts, _ in analysed], ["t"]))
        except SceneError as exc:     # the restart refuses it with this reason; the tables stand
            print(f"warning: {exc}", file=sys.stderr)
        if well_mixed is not None:
            times = sorted({*(settings.profile_times or analysed[0][2]["t"].unique()), well_mixed})
            analysed = [(run, ts, profiles_table(run, times, settings.window)) for run, ts, _ in analysed]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    several = len(analysed) > 1
    series, profiles, seeds, flows = [], [], [], []
    for run, ts, prof in analysed:
        flows.append(flow_table(run, settings.window))
        seeds.append(run.info.seed)
        target = out_dir / "seeds" / str(run.info.seed) if several else out_dir
        target.mkdir(parents=True, exist_ok=True)
        if several:
            ts.to_csv(target / "timeseries.csv", index=False)
            prof.to_csv(target / "profiles.csv", index=False)
        if run.span is not None:
            run.span.write(target, settings.profile_times or tuple(prof["t"].unique()), settings.window, run.species)
        series.append(ts)
        profiles.append(prof)
    combine_seeds(series, ["t"]).to_csv(out_dir / "timeseries.csv", index=False)
    combine_seeds(profiles, ["t", "y"]).to_csv(out_dir / "profiles.csv", index=False)
    # h per time as the seed mean of each seed's h (a top bin only some seeds fill must not change it)
    flow = combine_seeds([f.drop(columns="h") for f in flows], ["t", "y"])
    heights = combine_seeds([f.groupby("t", as_index=False)["h"].first() for f in flows], ["t"])
    flow = flow.merge(heights[["t", "h"]], on="t", how="left")
    flow[[*FLOW_COLUMNS, "n_seeds"]].to_csv(out_dir / "flow.csv", index=False)
    run = analysed[0][0]
    meta = {
        "label": settings.label,
        "runs": [str(r.info.path) for r, _, _ in analysed],
        "seeds": seeds,
        "skipped_runs": skipped,
        "species": list(run.species),
        "diameters": list(run.diameters),
        "bin_width": settings.bin_width,
        "average_window": settings.window,
        "profile_times": list(settings.profile_times),
        "well_mixed_time": well_mixed,
        "box": list(run.info.box),
        "base_area": run.area,
        "free_surface": f"phi falls to {obs.SURFACE_FRACTION} of its bulk value (analysis.dem.observables.layer_height)",
        "bulk_band": f"min({obs.BAND_DIAMETERS} d_max, h/4) from base and surface",
        "y_com, v_avg": "exact particle sums over flowing spheres",
        "frames": int(len(run.times)),
    }
    with open(out_dir / "dem_analysis.json", "w") as fh:
        json.dump(meta, fh, indent=2)
    return meta


def well_mixed_time(dem_ts) -> float:
    """The DEM's well-mixed point: the frame where the species' centres of mass are closest,
    the smallest spread ``max_i y_com_i - min_i y_com_i`` of the seed mean.

    The paper restarts its large-near-base model at t = 1000, where "the segregated layers ...
    reach a relatively well-mixed configuration (evident by nearly the same value of y_com for each
    species)"; this is that point of the run at any depth (``dem.restart_model_at: well_mixed``).

    ``dem_ts``: a DEM timeseries table (``t``, ``y_com_<species>``).

    Raises
    ------
    SceneError
        (field ``dem.restart_model_at``) when the spread is smallest at the run's last frame: the run
        ends before the layers have mixed, so a longer ``t_end`` is needed.
    """
    ycom = dem_ts[[c for c in dem_ts.columns if c.startswith("y_com_") and not c.endswith("_sd")]].to_numpy()
    at = int(np.argmin(ycom.max(axis=1) - ycom.min(axis=1)))
    if at == len(dem_ts) - 1:
        raise SceneError("DEM timeseries", "dem.restart_model_at",
                         f"well_mixed: the species' centres of mass are closest at the run's last frame "
                         f"(t = {float(dem_ts['t'].iloc[at]):g}), so the run ends before they mix; give it a longer t_end")
    return float(dem_ts["t"].iloc[at])


def frames_near(run_dir: str | Path, times: Sequence[float],
                columns: Sequence[str] = ("type", "radius", "x", "y", "z")) -> list:
    """The frame nearest each of ``times`` (for snapshots) of a run that passes the checks of
    :mod:`analysis.dem.runs`, each picked frame through the frame checks (in step order: the
    first picked is the frozen base's reference); reads only the files it needs."""
    info = RunInfo.read(run_dir)
    check_complete(info)
    files = checked_dump_files(info)
    file_times = info.time(np.array([dump_step(p) for p in files]))
    picks = [files[int(np.argmin(np.abs(file_times - t)))] for t in times]
    needed = sorted(set(picks), key=dump_step)
    check_frame = FrameChecker(info, needed)
    read = (*FRAME_CHECK_COLUMNS, *(c for c in columns if c not in FRAME_CHECK_COLUMNS))
    cache = {}
    for path in needed:
        frame = next(iter_run_frames([path], read))
        check_frame(frame)
        cache[path] = frame
    return [cache[p] for p in picks]
