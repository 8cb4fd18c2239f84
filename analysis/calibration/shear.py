"""Plane-shear cells (``kind: shear``, :mod:`lammps_inputs.shear_deck`): what a run measured.

A shear run is binned like a calibration chute (:func:`analysis.calibration.bulk.analyse_calibration_run`:
per-atom contact plus kinetic stress, the same bulk bins, ``I`` on the local volume-weighted
mean diameter), so its bulk points join the chutes' in one fit of mu(I) and phi(I). Beyond
that, the top wall's record (``wall.txt``) says what the cell imposed: the wall's speed, the
normal stress of the flowing spheres on it (to compare with the load P) and the wall friction
``mu_wall = tau_wall / sigma_wall``, whose steadiness is judged like the chutes' ``v_avg``.

Units: the model's (lengths d_s, time sqrt(d_s/g), stress rho_p g d_s with rho_p = 1). LAMMPS
forces are in m_s g with rho_p = 6/pi m_s/d_s^3, so a force F on the wall area A is the
stress F / (A rho_p).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from continuum.closures import inertial_number, mixture_diameter, mu_of_I, phi_of_I
from .bulk import CalibrationError, analyse_calibration_run, point_from_blocks, steady_state, write_bulk
from .settings import Settings
from analysis.dem.runs import RunError, RunInfo, check_complete

#: columns of the deck's ``wall.txt`` (LAMMPS fix ave/time) after its TimeStep
WALL_COLUMNS = ("t", "fx", "fy", "y_top", "vx_top", "vy_top")
#: columns of a Lees-Edwards cell's ``shear.txt`` after its TimeStep (stresses in LAMMPS units)
LEES_EDWARDS_COLUMNS = ("t", "pxx", "pyy", "pzz", "pxy", "volume", "height", "gammadot")


def _shear_block(run_dir: str | Path) -> tuple[RunInfo, Mapping]:
    info = RunInfo.read(run_dir)
    check_complete(info)
    shear = info.raw.get("shear")
    if not shear:
        raise RunError(info.meta_path, "shear", "not a shear run (no shear block in dem.json)")
    return info, shear


def _read_record(run_dir: str | Path, file_key: str, columns: Sequence[str]) -> tuple[RunInfo, dict[str, np.ndarray]]:
    """A complete shear run's LAMMPS ``fix ave/time`` record named by ``shear.<file_key>`` in
    dem.json, as columns (the TimeStep dropped); a short, misshapen or non-finite one is refused."""
    info, shear = _shear_block(run_dir)
    path = Path(run_dir) / shear[file_key]
    try:
        rows = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise RunError(path, "<file>", f"unreadable record ({exc})") from None
    if rows.shape[0] < 4 or rows.shape[1] != len(columns) + 1:
        raise RunError(path, "<file>", f"{rows.shape[0]} rows of {rows.shape[1]} columns: not the deck's record")
    if not np.all(np.isfinite(rows)):
        raise RunError(path, "<file>", "non-finite values: a damaged record")
    return info, dict(zip(columns, rows[:, 1:].T))


def read_wall_record(run_dir: str | Path) -> pd.DataFrame:
    """The top wall's record of a complete shear run, in model units.

    Returns
    -------
    pandas.DataFrame
        ``t`` (since the shear started), ``sigma_wall`` (normal stress of the flowing spheres
        on the wall, compressive positive), ``tau_wall`` (their shear stress against the
        wall's motion), ``mu_wall``, ``y_top`` (the wall's centre height above the bottom
        wall's surface), ``v_top`` (its x velocity).
    """
    info, rec = _read_record(run_dir, "wall_file", WALL_COLUMNS)
    area = info.box[0] * info.box[2]
    density = float(info.raw["density"])
    sigma = rec["fy"] / (area * density)
    tau = -rec["fx"] / (area * density)
    with np.errstate(invalid="ignore", divide="ignore"):
        mu = tau / sigma
    return pd.DataFrame({"t": rec["t"], "sigma_wall": sigma, "tau_wall": tau, "mu_wall": mu,
                         "y_top": rec["y_top"] - info.base_surface_y, "v_top": rec["vx_top"]})


def wall_summary(record: pd.DataFrame, t_start: float, pressure: float, velocity: float) -> dict[str, float]:
    """Means of the wall record over ``t >= t_start``, against what the deck imposed.

    ``sigma_wall_rel``: mean wall normal stress / P - 1; ``v_top_rel``: mean wall speed / V - 1.
    """
    w = record[record["t"] >= t_start - 1e-9]
    if len(w) < 2:
        raise CalibrationError(f"no wall record after t = {t_start:g}")
    out = {k: float(w[k].mean()) for k in ("sigma_wall", "tau_wall", "y_top", "v_top")}
    out["mu_wall"] = out["tau_wall"] / out["sigma_wall"]
    out["sigma_wall_se"] = float(w["sigma_wall"].std(ddof=1) / np.sqrt(len(w)))
    out["sigma_wall_rel"] = out["sigma_wall"] / pressure - 1.0
    out["v_top_rel"] = out["v_top"] / velocity - 1.0
    return out


def velocity_linearity(y: np.ndarray, v: np.ndarray, bulk: np.ndarray, velocity: float) -> dict[str, float]:
    """How close the bulk velocity profile is to a straight line.

    Returns the fitted ``slope`` (the bulk shear rate), ``intercept``, ``r2`` and
    ``max_deviation`` (largest |v - line| in the bulk, as a fraction of the wall speed).
    """
    y, v = np.asarray(y, float)[bulk], np.asarray(v, float)[bulk]
    if y.size < 3:
        raise CalibrationError(f"{y.size} bulk bins: too few for a velocity profile")
    slope, intercept = np.polyfit(y, v, 1)
    resid = v - (slope * y + intercept)
    r2 = 1.0 - float(np.sum(resid ** 2) / max(np.sum((v - v.mean()) ** 2), 1e-300))
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2,
            "max_deviation": float(np.max(np.abs(resid)) / velocity)}


def is_lees_edwards(run_dir: str | Path) -> bool:
    """Whether a complete shear run is a Lees-Edwards cell (no walls)."""
    return _shear_block(run_dir)[1].get("boundaries", "walls") == "lees-edwards"


def read_lees_edwards_record(run_dir: str | Path) -> pd.DataFrame:
    """The record of a complete Lees-Edwards run, in model units.

    Returns
    -------
    pandas.DataFrame
        ``t`` (since the shear started), ``P`` (mean pressure), ``sigma_yy``, ``tau`` (= -Pxy,
        positive for the imposed shear), ``mu = tau/P``, ``phi`` (solid volume / box volume),
        ``gammadot`` (the box's shear rate), ``height`` (box height, d_s).
    """
    return _lees_edwards_record(run_dir)[1]


def _lees_edwards_record(run_dir: str | Path) -> tuple[RunInfo, pd.DataFrame]:
    """:func:`read_lees_edwards_record` with the run's :class:`RunInfo` (dem.json read once)."""
    info, rec = _read_record(run_dir, "record_file", LEES_EDWARDS_COLUMNS)
    shear = info.raw["shear"]
    if np.any(rec["volume"] <= 0):
        raise RunError(Path(run_dir) / shear["record_file"], "<file>", "a non-positive volume: a damaged record")
    density = float(info.raw["density"])
    pressure = (rec["pxx"] + rec["pyy"] + rec["pzz"]) / (3.0 * density)
    tau = -rec["pxy"] / density
    with np.errstate(invalid="ignore", divide="ignore"):
        mu = tau / pressure
    return info, pd.DataFrame({"t": rec["t"], "P": pressure, "sigma_yy": rec["pyy"] / density, "tau": tau, "mu": mu,
                               "phi": float(shear["solid_volume"]) / rec["volume"], "gammadot": rec["gammadot"],
                               "height": rec["height"]})


def _record_means(rec: pd.DataFrame, d_mix: float) -> dict[str, float]:
    """``mu, I, phi`` of a stretch of a Lees-Edwards record (ratios of its means)."""
    P = float(rec["P"].mean())
    return {"mu": float(rec["tau"].mean()) / P, "I": float(inertial_number(float(rec["gammadot"].mean()), d_mix, P)),
            "phi": float(rec["phi"].mean())}


def analyse_lees_edwards_run(run_dirs: Sequence[str | Path], species: Sequence[str], diameters: Sequence[float],
                             t_end: float, settings: Settings):
    """Steady state and case point of one Lees-Edwards case (its seeds pooled).

    The cell is homogeneous: its point is the global stress over the steady window (the last
    ``settings.steady_fraction``), ``mu = tau/P``, ``I = gammadot d_mix / sqrt(P/rho_p)`` on
    the whole mixture's volume-weighted mean diameter, ``phi`` the solid volume over the box's,
    with standard errors from ``settings.blocks_per_seed`` time blocks per seed
    (:func:`analysis.calibration.bulk.point_from_blocks`). Steady as in the chutes
    (:func:`analysis.calibration.bulk.steady_state`), judged on what the cell responds with: mu
    and phi.

    Returns
    -------
    summary : dict
        ``state``, ``kind: shear``, ``boundaries``, ``pressure``, ``velocity``, ``target_I``,
        ``gap``, ``point``, ``mu``, ``I``, ``phi`` (the point's), ``P_over_sigma_yy``,
        ``sigma_yy_rel`` (window mean sigma_yy / P - 1: what the barostat held),
        ``shear_rate_rel`` (mean gammadot / the imposed - 1), per-seed ``mu_change``,
        ``phi_change``, ``seed_states``, ``window``.
    profiles : pandas.DataFrame
        One row (the whole cell as one bulk bin) in the columns of a calibration profile.
    series : pandas.DataFrame
        Every seed's record (column ``seed``).
    """
    t_start = t_end * (1.0 - settings.steady_fraction)
    blocks, per_seed, states, records = [], [], [], []
    shear, fractions, d_mix = None, None, None
    for run_dir in run_dirs:
        info, rec = _lees_edwards_record(run_dir)
        shear = info.raw["shear"]
        fractions = np.array([float(s["fraction_placed"]) for s in info.raw["species"]])
        d_mix = float(mixture_diameter(fractions, diameters))
        records.append(rec.assign(seed=str(run_dir)))
        t = rec["t"].to_numpy()
        mu_state, mu_change = steady_state(t, rec["mu"].to_numpy(), t_end - t_start, settings.tolerance, 0.0)
        phi_state, phi_change = steady_state(t, rec["phi"].to_numpy(), t_end - t_start, settings.tolerance, 0.0)
        states.append({"mu": (mu_state, mu_change), "phi": (phi_state, phi_change)})
        window = rec[rec["t"] >= t_start - 1e-9]
        if len(window) < 2:
            raise CalibrationError(f"{run_dir}: no record after t = {t_start:g}")
        per_seed.append(_record_means(window, d_mix))
        for part in np.array_split(np.arange(len(window)), min(settings.blocks_per_seed, len(window))):
            blocks.append(_record_means(window.iloc[part], d_mix))
    point = point_from_blocks(blocks, per_seed)
    bad = [(k, s[k][0]) for s in states for k in ("mu", "phi") if s[k][0] != "steady"]
    series = pd.concat(records, ignore_index=True)
    win = series[series["t"] >= t_start - 1e-9]
    P, syy = float(win["P"].mean()), float(win["sigma_yy"].mean())
    gd = float(win["gammadot"].mean())
    summary = {
        "state": "steady" if not bad else f"{bad[0][0]} {bad[0][1]}", "kind": "shear", "theta": None,
        "boundaries": "lees-edwards", "pressure": float(shear["pressure"]), "velocity": float(shear["velocity"]),
        "target_I": float(shear["target_I"]), "gap": float(shear["gap"]), "window": [t_start, t_end],
        "point": point, "mu": point["mu"], "I": point["I"], "phi": point["phi"],
        "P_over_sigma_yy": P / syy, "sigma_yy_rel": syy / float(shear["pressure"]) - 1.0,
        "shear_rate_rel": gd / float(shear["shear_rate"]) - 1.0,
        "mu_change": [s["mu"][1] for s in states], "phi_change": [s["phi"][1] for s in states],
        "seed_states": [{k: s[k][0] for k in s} for s in states], "n_bulk_bins": 1,
    }
    row = {"y": float(win["height"].mean()) / 2, "phi": point["phi"]}
    row.update({f"phi_{n}": point["phi"] * f for n, f in zip(species, fractions)})
    row.update(v=float("nan"), shear_rate=gd, P=P, sigma_yy=syy, tau=float(win["tau"].mean()), mu=point["mu"],
               I=point["I"], d_mix=d_mix, bulk=True)
    return summary, pd.DataFrame([row]), series


def analyse_shear_run(run_dirs: Sequence[str | Path], species: Sequence[str], diameters: Sequence[float],
                      t_end: float, settings: Settings):
    """Steady state, bulk profiles and wall measurements of one shear case (its seeds pooled).

    The bulk is binned as a calibration chute's. Steadiness is judged as in the chutes
    (:func:`analysis.calibration.bulk.steady_state`: the mean over each half of the last
    ``settings.steady_fraction`` of the run changes by less than ``settings.tolerance``), but
    on what the cell responds with to what it imposes: the wall friction ``mu_wall`` (the
    stress answering the imposed velocity) and the gap ``y_top`` (the dilation answering the
    imposed load). The chutes' ``v_avg`` says nothing here (the wall drives the flow; its
    mean only moves with the slip at either wall): its change is reported, not judged.

    Returns
    -------
    summary : dict
        As a chute's (``state``, ``mu``, ``I``, ``phi``, ...; ``theta`` is None) plus ``kind:
        shear``, ``pressure``, ``velocity``, ``target_I``, the wall means
        (:func:`wall_summary`), ``linearity`` (:func:`velocity_linearity`), ``mu_wall_change``.
    profiles, series : pandas.DataFrame
        As :func:`analysis.calibration.bulk.analyse_calibration_run`; ``series`` also holds the
        wall record (``mu_wall``, ``sigma_wall``, ``y_top`` per time, column ``seed``).
    """
    if is_lees_edwards(run_dirs[0]):
        return analyse_lees_edwards_run(run_dirs, species, diameters, t_end, settings)
    infos = [RunInfo.read(r) for r in run_dirs]
    shear = infos[0].raw.get("shear")
    if not shear:
        raise RunError(infos[0].meta_path, "shear", "not a shear run (no shear block in dem.json)")
    summary, profiles, series = analyse_calibration_run(run_dirs, 0.0, species, diameters, t_end,
                                                        dataclasses.replace(settings, v_arrest=0.0))
    t_start = t_end * (1.0 - settings.steady_fraction)
    records = [read_wall_record(r).assign(seed=str(r)) for r in run_dirs]
    record = pd.concat(records, ignore_index=True)
    states, gap_states = [], []
    for rec in records:
        t = rec["t"].to_numpy()
        states.append(steady_state(t, rec["mu_wall"].to_numpy(), t_end - t_start, settings.tolerance, 0.0))
        gap_states.append(steady_state(t, rec["y_top"].to_numpy(), t_end - t_start, settings.tolerance, 0.0))
    wall_state = next((s for s, _ in states if s != "steady"), "steady")
    gap_state = next((s for s, _ in gap_states if s != "steady"), "steady")
    summary.update(
        kind="shear", theta=None, pressure=float(shear["pressure"]), velocity=float(shear["velocity"]),
        target_I=float(shear["target_I"]), gap=float(shear["gap"]),
        mu_wall_change=[c for _, c in states], wall_state=wall_state,
        gap_change=[c for _, c in gap_states], gap_state=gap_state,
        v_avg_state=summary["state"],
        wall=wall_summary(record, t_start, float(shear["pressure"]), float(shear["velocity"])),
    )
    summary["state"] = ("steady" if wall_state == gap_state == "steady" else
                        f"mu_wall {wall_state}" if wall_state != "steady" else f"gap {gap_state}")
    bulk = profiles["bulk"].to_numpy(bool)
    if bulk.sum() >= 3:
        summary["linearity"] = velocity_linearity(profiles["y"].to_numpy(), profiles["v"].to_numpy(), bulk,
                                                  float(shear["velocity"]))
        # the bulk means over the bins, with I on the local mean diameter (the profiles' I)
        summary["I"] = float(profiles["I"][bulk].mean())
        summary["I_sd"] = float(profiles["I"][bulk].std(ddof=1))
    series = pd.concat([series, record.rename(columns={"t": "t"})], ignore_index=True)
    return summary, profiles, series


def shear_points(cases: Sequence[tuple[Mapping, pd.DataFrame]]) -> pd.DataFrame:
    """Bulk bins of the steady shear cases: ``case, I, mu, phi, d_mix`` (one row per bin)."""
    rows = []
    for summary, prof in cases:
        if summary["state"] != "steady":
            continue
        b = prof[prof["bulk"].astype(bool)]
        rows.append(pd.DataFrame({"case": summary.get("case", summary.get("scene", "")), "I": b["I"],
                                  "mu": b["mu"], "phi": b["phi"], "d_mix": b["d_mix"]}))
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=["case", "I", "mu", "phi", "d_mix"])


def write_shear_bulk(out_dir: str | Path, summary: Mapping, profiles: pd.DataFrame, series: pd.DataFrame) -> None:
    """A shear case's ``bulk.json``, ``profiles.csv`` and ``vavg.csv`` (as a calibration chute's)."""
    write_bulk(out_dir, summary, profiles, series)
    json.loads((Path(out_dir) / "bulk.json").read_text())     # written whole and readable


# ----------------------------------------------------------------------------------------
# mixtures against the monodisperse laws
# ----------------------------------------------------------------------------------------
def mean_diameters(f: np.ndarray, diameters: Sequence[float]) -> dict[str, np.ndarray]:
    """Local mean diameters of volume fractions ``f`` (species, bins) (each column sums to 1).

    ``volume``: ``sum f_i d_i`` (the paper's, the workbench's d_mix); ``harmonic``:
    ``1 / sum (f_i / d_i)`` (Sauter-like: surface-weighted); ``number``: ``sum n_i d_i / sum
    n_i`` with ``n_i ~ f_i / d_i^3``.
    """
    d = np.asarray(diameters, float)[:, None]
    f = np.asarray(f, float)
    n = f / d ** 3
    return {"volume": mixture_diameter(f, diameters), "harmonic": 1.0 / np.sum(f / d, axis=0),
            "number": np.sum(n * d, axis=0) / np.sum(n, axis=0)}


def mixture_deviation(cases: Sequence[tuple[Mapping, pd.DataFrame]], fit_mu: Mapping, fit_phi: Mapping):
    """How far the mixtures' bulk mu and phi lie from the monodisperse laws.

    For each steady mixture case and each mean diameter of :func:`mean_diameters`, ``I`` is
    rebuilt on that mean (``I_d = gammadot d / sqrt(P)``) and the bulk bins compared with
    ``mu(I_d)`` and ``phi_max - beta I_d`` of the fit.

    Returns
    -------
    table : pandas.DataFrame
        One row per case and mean: ``case, species, mean, I, mu, mu_mono, dmu, dmu_se, phi,
        phi_mono, dphi, dphi_se, n_bins`` (``d...`` mixture minus mono, bin means).
    summary : dict
        Per mean: RMS of ``dmu`` and ``dphi`` over all bins of all cases (``rms_dmu``,
        ``rms_dphi``) and the mean relative mu deviation; ``best`` names the mean with the
        smallest RMS of dmu; ``cases_rejected`` those not steady.
    """
    v, w = fit_mu["values"], fit_phi["values"]
    rows, pooled = [], {}
    rejected = {}
    for summary, prof in cases:
        case = str(summary.get("case", summary.get("scene")))
        if summary["state"] != "steady":
            rejected[case] = summary["state"]
            continue
        names, diameters = summary["species"], summary["diameters"]
        b = prof[prof["bulk"].astype(bool)]
        phi = b["phi"].to_numpy()
        f = np.array([b[f"phi_{n}"].to_numpy() / phi for n in names])
        means = mean_diameters(f, diameters)
        for mean, d in means.items():
            I = inertial_number(b["shear_rate"].to_numpy(), d, b["P"].to_numpy())
            mu_mono = mu_of_I(I, v["mu_s"], v["mu_m"], v["I0"])
            phi_mono = phi_of_I(I, w["phi_max"], w["beta"])
            dmu, dphi = b["mu"].to_numpy() - mu_mono, phi - phi_mono
            pooled.setdefault(mean, []).append((dmu, dphi, dmu / mu_mono))
            n = len(b)
            point = summary.get("point") or {}
            # a Lees-Edwards cell is one bin: its errors are its point's (time blocks)
            dmu_se = float(dmu.std(ddof=1) / np.sqrt(n)) if n > 1 else float(point.get("mu_se", float("nan")))
            dphi_se = float(dphi.std(ddof=1) / np.sqrt(n)) if n > 1 else float(point.get("phi_se", float("nan")))
            rows.append({"case": case, "species": ":".join(f"{x:g}" for x in diameters), "mean": mean,
                         "target_I": summary.get("target_I"), "I": float(I.mean()), "mu": float(b["mu"].mean()),
                         "mu_mono": float(mu_mono.mean()), "dmu": float(dmu.mean()), "dmu_se": dmu_se,
                         "phi": float(phi.mean()), "phi_mono": float(phi_mono.mean()), "dphi": float(dphi.mean()),
                         "dphi_se": dphi_se, "n_bins": n})
    table = pd.DataFrame(rows)
    out = {"cases_rejected": rejected, "means": {}}
    for mean, parts in pooled.items():
        dmu = np.concatenate([p[0] for p in parts])
        dphi = np.concatenate([p[1] for p in parts])
        rel = np.concatenate([p[2] for p in parts])
        out["means"][mean] = {"rms_dmu": float(np.sqrt(np.mean(dmu ** 2))), "mean_dmu": float(dmu.mean()),
                              "mean_rel_dmu": float(rel.mean()), "rms_dphi": float(np.sqrt(np.mean(dphi ** 2))),
                              "mean_dphi": float(dphi.mean()), "n_bins": int(dmu.size)}
    if out["means"]:
        out["best"] = min(out["means"], key=lambda m: out["means"][m]["rms_dmu"])
    return table, out
