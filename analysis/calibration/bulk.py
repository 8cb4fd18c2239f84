"""The steady state and the bulk state of calibration runs (chutes; the shear cells build on
it, :mod:`analysis.calibration.shear`), the points they give the fits, and their files.

From the DEM stress per bin (:mod:`analysis.calibration.stress`: contact plus kinetic parts), in
the bulk (a band of ``min(2 d_max, h/4)`` next to base and surface left out, as for
``phi_avg``): ``mu = tau/P``, ``I = gammadot d / sqrt(P/rho_p)`` and ``phi`` of each run, with
standard errors from time blocks of each seed (:func:`case_point`).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from analysis.dem import observables as obs
from analysis.dem.runs import RunInfo, check_same_deck
from continuum.closures import inertial_number, mixture_diameter

from .settings import Settings
from .stress import StressFrame, stress_frames


class CalibrationError(ValueError):
    """The DEM does not support a fit (too few steady angles, no steady state ...)."""


# ----------------------------------------------------------------------------------------
# steady state and bulk profiles of one run
# ----------------------------------------------------------------------------------------
def steady_state(t: np.ndarray, v_avg: np.ndarray, window: float, tolerance: float,
                 v_arrest: float) -> tuple[str, float]:
    """Whether a run reached a steady flow over its last ``window`` time units.

    The window is split in halves; the relative change of the mean ``v_avg`` between them
    must stay below ``tolerance``.

    Returns
    -------
    state : str
        ``"steady"``, ``"arrested"`` (``v_avg`` at the end below ``v_arrest``),
        ``"accelerating"`` or ``"decelerating"`` (change above the tolerance), or
        ``"too short"`` (fewer than 4 samples in the window).
    change : float
        Relative change of the mean velocity between the halves of the window.
    """
    t, v = np.asarray(t, float), np.asarray(v_avg, float)
    sel = t >= t[-1] - window
    if sel.sum() < 4:
        return "too short", float("nan")
    tw, vw = t[sel], v[sel]
    mid = 0.5 * (tw[0] + tw[-1])
    first, second = vw[tw <= mid].mean(), vw[tw > mid].mean()
    if abs(vw[-max(1, sel.sum() // 4):].mean()) < v_arrest:
        return "arrested", float("nan")
    change = float((second - first) / max(abs(vw.mean()), 1e-12))
    if abs(change) <= tolerance:
        return "steady", change
    return ("accelerating" if change > 0 else "decelerating"), change


@dataclasses.dataclass(frozen=True)
class BulkState:
    """Time-averaged profiles of a steady window, and the bulk bins (model units)."""

    y: np.ndarray
    phi: np.ndarray
    v: np.ndarray
    shear_rate: np.ndarray
    pressure: np.ndarray      # mean pressure (Pxx + Pyy + Pzz)/3
    sigma_yy: np.ndarray
    tau: np.ndarray
    bulk: np.ndarray          # bool mask of the bulk bins
    h: float
    n_frames: int

    @property
    def mu(self) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.abs(self.tau) / self.pressure

    def inertial_number(self, d_mix: np.ndarray | float = 1.0) -> np.ndarray:
        """``I = |gammadot| d / sqrt(P/rho_p)`` (rho_p = 1; :func:`continuum.closures.inertial_number`)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return inertial_number(self.shear_rate, d_mix, self.pressure)


def frame_v_avg(frames: Sequence[StressFrame]) -> tuple[np.ndarray, np.ndarray]:
    """Times and mass-weighted mean velocity of binned stress frames."""
    t = np.array([f.t for f in frames])
    v = np.array([np.nansum(f.phi * f.v) / max(f.phi.sum(), 1e-300) for f in frames])
    return t, v


def bulk_state(frames: Sequence[StressFrame], y: np.ndarray, t_start: float, diameters: Sequence[float],
               extra: Mapping[str, np.ndarray] | None = None) -> BulkState:
    """Average frames at ``t >= t_start`` and mark the bulk bins.

    ``gammadot`` is the centred difference of the averaged velocity profile; the bulk leaves
    out ``min(2 d_max, h/4)`` next to the base and below the free surface ``h``
    (:func:`analysis.dem.observables.layer_height`), and bins without pressure.
    """
    sel = [f for f in frames if f.t >= t_start - 1e-9]
    if not sel:
        raise CalibrationError(f"no frame after t = {t_start:g}")
    phi = np.mean([f.phi for f in sel], axis=0)
    mom = np.mean([f.phi * f.v for f in sel], axis=0)
    stress = np.mean([f.stress for f in sel], axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.where(phi > 0, mom / phi, np.nan)
    dy = float(y[1] - y[0]) if len(y) > 1 else 1.0
    h = obs.layer_height(y, phi, diameters, dy=dy)
    band = obs.bulk_band(diameters, h)
    pressure = stress[:3].mean(axis=0)
    shear = np.gradient(np.nan_to_num(v), y)
    bulk = (y >= band) & (y <= h - band) & (pressure > 0) & (phi > 0) & (stress[1] > 0)
    return BulkState(y=y, phi=phi, v=v, shear_rate=shear, pressure=pressure, sigma_yy=stress[1], tau=stress[3],
                     bulk=bulk, h=float(h), n_frames=len(sel))


def angle_summary(state: BulkState, theta_deg: float) -> dict[str, float]:
    """Bulk means of one steady run: mu, I, phi, P/sigma_yy and the momentum check tau/sigma_yy vs tan(theta)."""
    b = state.bulk
    I = state.inertial_number()[b]
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = (state.pressure / state.sigma_yy)[b]
        tau_ratio = (state.tau / state.sigma_yy)[b]
    return {
        "theta": float(theta_deg), "tan_theta": math.tan(math.radians(theta_deg)),
        "mu": float(np.mean(state.mu[b])), "mu_sd": float(np.std(state.mu[b], ddof=1)),
        "I": float(np.mean(I)), "I_sd": float(np.std(I, ddof=1)),
        "phi": float(np.mean(state.phi[b])), "phi_sd": float(np.std(state.phi[b], ddof=1)),
        "P_over_sigma_yy": float(np.mean(ratio)), "P_over_sigma_yy_sd": float(np.std(ratio, ddof=1)),
        "tau_over_sigma_yy": float(np.mean(tau_ratio)),
        "h": state.h, "n_bulk_bins": int(b.sum()), "n_frames": state.n_frames,
    }


def analyse_calibration_run(run_dirs: Sequence[str | Path], theta_deg: float, species: Sequence[str],
                            diameters: Sequence[float], t_end: float, settings: Settings):
    """Steady state and bulk state of one calibration case (its seeds pooled).

    Returns
    -------
    summary : dict
        ``state`` (steady only if every seed is), per-seed states and velocity changes, the
        window, and (steady or not) the bulk means of :func:`angle_summary`.
    profiles : pandas.DataFrame
        Time-averaged profiles of the window: ``y, phi, phi_<sp>, v, shear_rate, P,
        sigma_yy, tau, mu, I, d_mix, bulk``.
    series : pandas.DataFrame
        ``t, v_avg`` of every seed (column ``seed``).
    """
    infos = [RunInfo.read(r) for r in run_dirs]
    for other in infos[1:]:
        check_same_deck(infos[0], other)
    t_start = t_end * (1.0 - settings.steady_fraction)
    window = t_end - t_start
    frames, seed_frames, states, changes, series = [], [], [], [], []
    read = [stress_frames(run_dir, settings.bin_width) for run_dir in run_dirs]
    # seeds may cover different heights (a shear cell's lid settles per seed): the same bins
    # from y = 0, the shorter ones padded with empty bins
    ys = max((bins.centres for bins, _ in read), key=len)
    for run_dir, (_, fr) in zip(run_dirs, read):
        fr = [_padded(f, len(ys)) for f in fr]
        seed_frames.append([f for f in fr if f.t >= t_start - 1e-9])
        t, v = frame_v_avg(fr)
        state, change = steady_state(t, v, window, settings.tolerance, settings.v_arrest)
        states.append(state)
        changes.append(change)
        series.append(pd.DataFrame({"seed": str(run_dir), "t": t, "v_avg": v}))
        frames += fr
    state = "steady" if all(s == "steady" for s in states) else next(s for s in states if s != "steady")
    bulk = bulk_state(frames, ys, t_start, diameters)
    phi_sp = np.mean([f.phi_species for f in frames if f.t >= t_start - 1e-9], axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        f_sp = np.where(bulk.phi > 0, phi_sp / bulk.phi, np.nan)
    d_mix = mixture_diameter(np.nan_to_num(f_sp), diameters)
    prof = {"y": bulk.y, "phi": bulk.phi}
    prof.update({f"phi_{n}": phi_sp[k] for k, n in enumerate(species)})
    prof.update(v=bulk.v, shear_rate=bulk.shear_rate, P=bulk.pressure, sigma_yy=bulk.sigma_yy, tau=bulk.tau,
                mu=bulk.mu, I=bulk.inertial_number(np.where(d_mix > 0, d_mix, 1.0)), d_mix=d_mix, bulk=bulk.bulk)
    filled = np.flatnonzero(bulk.phi > 0)
    top = int(filled[-1]) + 2 if filled.size else 0        # the layer and one empty bin above it
    prof = {k: v[:top] for k, v in prof.items()}
    summary = {"theta": float(theta_deg), "state": state, "seed_states": states, "v_avg_change": changes,
               "window": [t_start, t_end], "v_avg_end": float(series[0]["v_avg"].iloc[-1])}
    if bulk.bulk.sum() >= 2:
        summary.update(angle_summary(bulk, theta_deg))
        summary["point"] = case_point(seed_frames, ys, diameters, bulk.bulk, settings.blocks_per_seed)
    return summary, pd.DataFrame(prof), pd.concat(series, ignore_index=True)


def _padded(frame: StressFrame, n: int) -> StressFrame:
    """``frame`` with empty bins (no material, no stress) appended up to ``n`` bins."""
    extra = n - frame.phi.shape[-1]
    if extra <= 0:
        return frame
    pad = lambda a: np.concatenate([a, np.zeros(a.shape[:-1] + (extra,))], axis=-1)  # noqa: E731
    return dataclasses.replace(frame, phi=pad(frame.phi), phi_species=pad(frame.phi_species), v=pad(frame.v),
                               stress=pad(frame.stress), contact=pad(frame.contact))


def _bulk_means(frames: Sequence[StressFrame], y: np.ndarray, diameters: Sequence[float], mask: np.ndarray) -> dict:
    """Bulk means (over the bins ``mask``) of mu, I (on the local mean diameter) and phi of averaged frames."""
    state = bulk_state(frames, y, -math.inf, diameters)
    phi_sp = np.mean([f.phi_species for f in frames], axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        # sum_i d_i phi_i / phi: the fractions phi_i / phi normalised after the sum
        d_mix = mixture_diameter(phi_sp, diameters) / state.phi
    m = mask & (state.pressure > 0) & (state.phi > 0)
    return {"mu": float(np.mean(state.mu[m])), "I": float(np.mean(state.inertial_number(d_mix)[m])),
            "phi": float(np.mean(state.phi[m]))}


def case_point(seed_frames: Sequence[Sequence[StressFrame]], y: np.ndarray, diameters: Sequence[float],
               mask: np.ndarray, blocks_per_seed: int) -> dict:
    """One steady case as one point of mu(I) and phi(I), with standard errors from time blocks.

    Each seed's window (``seed_frames``: its frames at ``t >= t_start``) is cut into
    ``blocks_per_seed`` consecutive blocks (fewer if it has fewer frames); each block's frames
    are averaged and reduced to the bulk means (bins ``mask``, the whole window's bulk) of mu,
    I and phi, as the window's summary is. The point is the mean over all blocks of all
    seeds; its standard errors are the blocks' standard deviation over sqrt(blocks). Blocks
    of one seed are consecutive and may be correlated where a block spans little strain, so
    where a case has several seeds their spread is reported beside it (``seed_values``).

    Returns
    -------
    dict
        ``mu, I, phi`` and ``mu_se, I_se, phi_se`` (NaN with one block), ``n_blocks``,
        ``seed_values`` (per seed: ``mu, I, phi`` over its whole window).
    """
    blocks, per_seed = [], []
    for frames in seed_frames:
        if not frames:
            continue
        per_seed.append(_bulk_means(frames, y, diameters, mask))
        for part in np.array_split(np.arange(len(frames)), min(blocks_per_seed, len(frames))):
            blocks.append(_bulk_means([frames[i] for i in part], y, diameters, mask))
    return point_from_blocks(blocks, per_seed)


def point_from_blocks(blocks: Sequence[Mapping[str, float]], seed_values: Sequence[Mapping[str, float]]) -> dict:
    """A case point from its time blocks' ``mu, I, phi``: their means, and standard errors from
    their spread (NaN with one block); ``seed_values`` (each seed's whole window) kept beside."""
    if not blocks:
        raise CalibrationError("no sample in the steady window: no case point")
    out: dict = {}
    for key in ("mu", "I", "phi"):
        values = np.array([b[key] for b in blocks], float)
        out[key] = float(values.mean())
        out[f"{key}_se"] = float(values.std(ddof=1) / math.sqrt(values.size)) if values.size > 1 else float("nan")
    out["n_blocks"] = len(blocks)
    out["seed_values"] = [dict(v) for v in seed_values]
    return out


def plain_json(obj):
    """numpy scalars and tuples -> plain YAML types."""
    if isinstance(obj, Mapping):
        return {str(k): plain_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain_json(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    return obj


# ----------------------------------------------------------------------------------------
# files of the workflow
# ----------------------------------------------------------------------------------------
BULK_FILES = ("bulk.json", "profiles.csv", "vavg.csv")


def write_bulk(out_dir: str | Path, summary: Mapping, profiles, series) -> None:
    """A calibration case's ``bulk.json``, ``profiles.csv`` and ``vavg.csv``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "bulk.json").write_text(json.dumps(plain_json(summary), indent=1))
    profiles.to_csv(out_dir / "profiles.csv", index=False)
    series.to_csv(out_dir / "vavg.csv", index=False)


def read_bulk(case_dir: str | Path):
    """``(summary, profiles)`` written by :func:`write_bulk`."""
    case_dir = Path(case_dir)
    return json.loads((case_dir / "bulk.json").read_text()), pd.read_csv(case_dir / "profiles.csv")
