"""Model vs DEM: the model evaluated at the DEM's bins and times, and the errors.

Both sides are read as the shared tables (``timeseries.csv``, ``profiles.csv``; docs/INTERFACES.md).
The model is interpolated onto the DEM:

- profiles: linearly in ``y`` at the DEM bin centres, and linearly in time between the two
  model profile times around each DEM profile time (exact when the times coincide, as
  when both follow the scene's ``profile_times``). Only bins inside both layers count:
  ``y <= min(h_DEM(t), h_model(t))``, with ``h`` from each side's timeseries.
- timeseries: linearly in time at the DEM's times within the model's time range.

Errors (``errors.json`` / one ``summary.csv`` row per scene):

- ``rms_f_<sp>`` per profile time (``profile_errors.csv``): RMS over bins of
  ``f_model - f_DEM``; ``rms_f_<sp>`` in the summary is the mean over profile times after
  ``t = 0`` (the start, where both hold the initial state, would flatter the model);
- ``ycom_max_<sp>``, ``ycom_rms_<sp>``: max and RMS over DEM times of
  ``|y_com,model - y_com,DEM|`` (d_s), with the DEM seed spread ``ycom_sd_<sp>`` (mean over
  times of the seed sd, when several seeds ran) to read them against;
- ``v_avg_rel``, ``phi_avg_rel``: relative RMS error, ``RMS(model - DEM) / RMS(DEM)`` over
  DEM times (dividing by the RMS keeps the start, where ``v_avg = 0``, harmless), and the
  seed spread relative the same way (``v_avg_sd_rel``, ``phi_avg_sd_rel``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from scene import SceneError
from scene.solids import depth_at_rest

#: Columns every model table must hold, without NaN (``y_com_<sp>`` / ``f_<sp>`` per species too).
MODEL_TIMESERIES_COLUMNS = ("t", "h", "v_avg", "phi_avg")
MODEL_PROFILE_COLUMNS = ("t", "y", "phi")


class CompareError(SceneError):
    """Tables that cannot be compared; names the file, the column (or field) and the reason."""

    def __init__(self, origin: str | Path, field: str, reason: str):
        super().__init__(str(origin), field, reason)


def species_of(table: pd.DataFrame, prefix: str) -> list[str]:
    """Species names from columns ``<prefix><name>`` (``_sd`` columns left out)."""
    return [c[len(prefix):] for c in table.columns if c.startswith(prefix) and not c.endswith("_sd")]


#: the largest excess of a concentration beyond [0, 1] that is round-off (a model keeps f
#: within 2.2e-16 of its bounds, and its tables hold 8 significant digits)
F_ROUNDOFF = 1e-9


def require_kind(directory: str | Path, option: str, kinds: Sequence[str]) -> None:
    """Refuse a folder whose manifest (or marker file, scene.outputs) says it holds another
    kind of output than ``kinds`` (the first named): a model run given as the DEM, a DEM
    table folder given as the model. A folder of bare tables passes."""
    from scene import OUTPUT_KINDS, output_kind

    kind = output_kind(directory)
    if kind is not None and kind not in kinds:
        raise CompareError(directory, option, f"holds {OUTPUT_KINDS[kind]}, not {OUTPUT_KINDS[kinds[0]]}")


def check_table_values(path: str | Path, table: pd.DataFrame) -> None:
    """Refuse a damaged table: a value that is not a finite number (except ``f_*`` and ``v``
    of an empty DEM bin, ``phi = 0``, and a missing seed spread ``*_sd``), or a concentration
    ``f_*`` outside [0, 1] by more than :data:`F_ROUNDOFF`."""
    empty = (pd.to_numeric(table["phi"], errors="coerce") == 0).to_numpy() if "phi" in table else None
    for col in table.columns:
        values = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if col.endswith("_sd"):
            bad &= ~np.isnan(values)
        elif empty is not None and (col == "v" or col.startswith("f_")):
            bad &= ~(np.isnan(values) & empty)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise CompareError(path, col, f"not a finite number in row {k + 1} of {len(table)} (t = "
                               f"{table['t'].iloc[k]}): {table[col].iloc[k]}; the table is damaged")
        if col.startswith("f_") and not col.endswith("_sd"):
            outside = np.flatnonzero((values < -F_ROUNDOFF) | (values > 1 + F_ROUNDOFF))
            if outside.size:
                k = int(outside[0])
                raise CompareError(path, col, f"{values[k]:.10g} in row {k + 1} of {len(table)} (t = "
                                   f"{table['t'].iloc[k]}) lies outside [0, 1] beyond round-off: the table is damaged")


def _read_csv(path: Path, missing: str) -> pd.DataFrame:
    """The table at ``path``; :class:`CompareError` (field: its file name) when it is a folder,
    absent (``missing``: the reason) or unreadable."""
    if path.is_dir():
        raise CompareError(path, path.name, "is a folder, not a table")
    if not path.is_file():
        raise CompareError(path, path.name, missing)
    try:
        return pd.read_csv(path)
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise CompareError(path, path.name, f"not a readable table ({str(exc).strip().splitlines()[0]})") from None


def read_tables(directory: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``timeseries.csv`` and ``profiles.csv`` of an output directory, their values checked
    (:func:`check_table_values`)."""
    directory = Path(directory)
    if directory.is_file():
        raise CompareError(directory, "<folder>", "is a file, not a folder of tables")
    out = []
    for name in ("timeseries.csv", "profiles.csv"):
        path = directory / name
        table = _read_csv(path, "missing (expected the tables of docs/INTERFACES.md)")
        if "t" not in table or table.empty:
            raise CompareError(path, "t", "no rows" if "t" in table else "missing column")
        check_table_values(path, table)
        out.append(table)
    return out[0], out[1]


def _tol(t: float) -> float:
    return 1e-9 * max(1.0, abs(t))


def check_model_tables(model_dir: str | Path, model_ts: pd.DataFrame, model_prof: pd.DataFrame,
                       dem_ts: pd.DataFrame, dem_prof: pd.DataFrame, species: Sequence[str],
                       model_run: bool = True) -> None:
    """Refuse model tables that are damaged, and (``model_run``: the tables are a model's, on
    fixed cells) a profile short of rows or tables that end before the DEM run.

    Raises
    ------
    CompareError
        A needed column missing or holding NaN (or a non-number); times not increasing; the
        timeseries or the profiles ending before the DEM's last time (a truncated table); a
        profile with fewer rows than the others (a table cut inside its last profile).
    """
    model_dir = Path(model_dir)
    for name, table, needed, prefix in (("timeseries.csv", model_ts, MODEL_TIMESERIES_COLUMNS, "y_com_"),
                                        ("profiles.csv", model_prof, MODEL_PROFILE_COLUMNS, "f_")):
        path = model_dir / name
        # DEM tables in the model's place leave f empty where a bin holds no sphere
        per_species = [f"{prefix}{s}" for s in species] if (model_run or prefix == "y_com_") else []
        for col in (*needed, *per_species):
            if col not in table:
                raise CompareError(path, col, "missing column")
            values = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                k = int(bad[0])
                raise CompareError(path, col, f"not a finite number in row {k + 1} of {len(table)} (t = "
                                   f"{table['t'].iloc[k]}){' and ' + str(bad.size - 1) + ' more' if bad.size > 1 else ''}"
                                   ": the model table is damaged")
    ts_path, prof_path = model_dir / "timeseries.csv", model_dir / "profiles.csv"
    t = model_ts["t"].to_numpy(dtype=float)
    if np.any(np.diff(t) <= 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
        raise CompareError(ts_path, "t", f"not increasing at row {k + 1} (t = {t[k]:g} after {t[k - 1]:g})")
    if not model_run:
        return
    rows = model_prof.groupby("t", sort=True).size()
    if rows.nunique() > 1:
        short = rows[rows != rows.max()]
        raise CompareError(prof_path, "y", f"the profile at t = {short.index[0]:g} has {int(short.iloc[0])} rows, "
                           f"the others {int(rows.max())}: table truncated or corrupt")
    t_dem = float(dem_ts["t"].max())
    if t[-1] < t_dem - _tol(t_dem):
        raise CompareError(ts_path, "t", f"ends at {t[-1]:g}, before the DEM's last time {t_dem:g}: table truncated")
    t_prof = float(dem_prof["t"].max()) if len(dem_prof) else 0.0
    if float(rows.index.max()) < t_prof - _tol(t_prof):
        raise CompareError(prof_path, "t", f"last profile at {float(rows.index.max()):g}, before the DEM's last "
                           f"profile time {t_prof:g}: table truncated")


def _profile_at(model: pd.DataFrame, t: float, y: np.ndarray, columns: Sequence[str]) -> dict[str, np.ndarray]:
    """Model columns at ``(t, y)``: linear in y within each model time, linear between times."""
    times = np.sort(model["t"].unique())
    if t < times[0] - 1e-9 or t > times[-1] + 1e-9:
        return {}
    k = int(np.clip(np.searchsorted(times, t), 1, len(times) - 1)) if len(times) > 1 else 0
    t0, t1 = (times[k - 1], times[k]) if len(times) > 1 else (times[0], times[0])
    if abs(t - t0) < 1e-9 * max(1, abs(t)):
        t1 = t0
    elif abs(t - t1) < 1e-9 * max(1, abs(t)):
        t0 = t1
    out = {}
    w = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
    for col in columns:
        vals = []
        for tk in (t0, t1):
            rows = model[np.isclose(model["t"], tk)].sort_values("y")
            ok = rows[col].notna()
            vals.append(np.interp(y, rows["y"][ok], rows[col][ok], left=np.nan, right=np.nan)
                        if ok.any() else np.full(len(y), np.nan))
        out[col] = (1 - w) * vals[0] + w * vals[1]
    return out


def matched_h_min(dem_ts: pd.DataFrame, phi_max: float) -> float:
    """Depth at rest (d_s) of the model matched to a DEM layer: the DEM's flowing solid volume
    per base area at t = 0 (``solid_depth``) over the model's ``phi_max`` (the same material)."""
    return depth_at_rest(float(dem_ts["solid_depth"].iloc[0]), phi_max)


def nearest_time(table: pd.DataFrame, t: float) -> float:
    """The time of ``table`` (its ``t`` column, e.g. a profile table's) nearest ``t``."""
    times = table["t"].unique()
    return times[np.argmin(np.abs(times - t))]


def restart_state(dem_ts: pd.DataFrame, dem_prof: pd.DataFrame, t0: float) -> tuple[pd.DataFrame, float]:
    """The DEM's binned state at its profile time nearest ``t0``, as an initial table of the
    model (:mod:`scene.init_table`): the profiles there with the layer height ``h`` of the DEM
    frame nearest that time (it maps ``y`` to ``xi = y/h``). Returns the table and its time."""
    t_near = nearest_time(dem_prof, t0)
    state = dem_prof[dem_prof["t"] == t_near].copy()
    state["h"] = float(dem_ts["h"].iloc[(dem_ts["t"] - t_near).abs().argmin()])
    return state, float(t_near)


def model_at_dem_times(model_ts: pd.DataFrame, dem_ts: pd.DataFrame) -> pd.DataFrame:
    """The model's timeseries at the DEM's times (the timeseries half of :func:`model_at_dem`);
    DEM times outside the model's range are left out."""
    ts_cols = [c for c in model_ts.columns if c != "t" and c in dem_ts.columns]
    tm = model_ts["t"].to_numpy()
    t = dem_ts["t"].to_numpy()
    t = t[(t >= tm.min() - 1e-9) & (t <= tm.max() + 1e-9)]
    return pd.DataFrame({"t": t, **{c: np.interp(t, tm, model_ts[c].to_numpy()) for c in ts_cols}})


def model_at_dem(model_ts: pd.DataFrame, model_prof: pd.DataFrame, dem_ts: pd.DataFrame,
                 dem_prof: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The model evaluated at the DEM's times (timeseries) and bins and profile times (profiles).

    Returns tables with the DEM's ``t`` (and ``y``) and the model's values; rows outside the
    model's time range are left out, profile bins outside the model's layer are NaN.
    """
    ts = model_at_dem_times(model_ts, dem_ts)
    prof_cols = [c for c in ("phi", "v", *[f"f_{s}" for s in species_of(model_prof, "f_")]) if c in dem_prof]
    parts = []
    for t_p, rows in dem_prof.groupby("t", sort=True):
        y = rows["y"].to_numpy()
        vals = _profile_at(model_prof, float(t_p), y, prof_cols)
        if vals:
            parts.append(pd.DataFrame({"t": float(t_p), "y": y, **vals}))
    prof = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=["t", "y", *prof_cols])
    return ts, prof


def rms(x) -> float:
    """Root mean square of the finite entries of ``x`` (nan when none is finite): the one RMS of
    every comparison, verdict and accuracy table."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x ** 2))) if x.size else float("nan")


def profile_errors(model_prof_at: pd.DataFrame, dem_prof: pd.DataFrame, dem_ts: pd.DataFrame,
                   model_ts: pd.DataFrame, species: Sequence[str]) -> pd.DataFrame:
    """RMS over bins of ``f_model - f_DEM`` (and of ``phi``) at each DEM profile time."""
    rows = []
    for t_p, dem_rows in dem_prof.groupby("t", sort=True):
        mod_rows = model_prof_at[np.isclose(model_prof_at["t"], t_p)]
        if mod_rows.empty:
            continue
        h = min(np.interp(t_p, dem_ts["t"], dem_ts["h"]), np.interp(t_p, model_ts["t"], model_ts["h"]))
        inside = (dem_rows["y"].to_numpy() <= h) & (dem_rows["y"].to_numpy() >= 0)
        row = {"t": float(t_p), "n_bins": int(inside.sum()), "h_used": float(h)}
        for s in species:
            d = mod_rows[f"f_{s}"].to_numpy() - dem_rows[f"f_{s}"].to_numpy()
            row[f"rms_f_{s}"] = rms(d[inside])
        if "phi" in mod_rows:
            row["rms_phi"] = rms((mod_rows["phi"].to_numpy() - dem_rows["phi"].to_numpy())[inside])
        rows.append(row)
    return pd.DataFrame(rows)


def timeseries_errors(model_ts_at: pd.DataFrame, dem_ts: pd.DataFrame, species: Sequence[str]) -> dict:
    """Max and RMS ``y_com`` errors, relative RMS ``v_avg`` and ``phi_avg`` errors (module doc)."""
    dem = dem_ts.set_index(dem_ts["t"].round(9)).loc[model_ts_at["t"].round(9)]
    out = {"n_times": int(len(model_ts_at))}
    for s in species:
        d = np.abs(model_ts_at[f"y_com_{s}"].to_numpy() - dem[f"y_com_{s}"].to_numpy())
        out[f"ycom_max_{s}"] = float(np.nanmax(d)) if d.size else float("nan")
        out[f"ycom_rms_{s}"] = rms(d)
        if f"y_com_{s}_sd" in dem:
            out[f"ycom_sd_{s}"] = float(np.nanmean(dem[f"y_com_{s}_sd"]))
    for col in ("v_avg", "phi_avg", "h"):
        if col in model_ts_at and col in dem:
            ref = rms(dem[col].to_numpy())
            out[f"{col}_rel"] = rms(model_ts_at[col].to_numpy() - dem[col].to_numpy()) / ref if ref else float("nan")
            if f"{col}_sd" in dem:
                out[f"{col}_sd_rel"] = rms(dem[f"{col}_sd"].to_numpy()) / ref if ref else float("nan")
    return out


def flow_state(timeseries: pd.DataFrame, v_arrest: float | None = None, last_fraction: float = 0.2) -> str:
    """``"arrested"`` if ``v_avg`` over the last ``last_fraction`` of the run stays below
    ``v_arrest`` (sqrt(g d_s); default: the calibration's, ``calibration.v_arrest`` of the
    workflow config): a layer below its flow threshold, which no flowing model matches;
    else ``"flowing"``."""
    if v_arrest is None:
        from analysis.calibration.settings import calibration_default

        v_arrest = float(calibration_default("v_arrest"))
    t = timeseries["t"].to_numpy()
    late = t >= t[0] + (1 - last_fraction) * (t[-1] - t[0])
    return "arrested" if float(np.abs(timeseries["v_avg"].to_numpy()[late]).mean()) < v_arrest else "flowing"


def compare(model_dir: str | Path, dem_dir: str | Path, out_dir: str | Path, name: str | None = None,
            v_arrest: float | None = None, model_run: bool = True) -> dict:
    """Compare one scene; write ``model_at_dem_timeseries.csv``, ``model_at_dem_profiles.csv``,
    ``profile_errors.csv``, ``errors.json`` and a one-row ``summary.csv``. Returns the summary.

    Damaged model tables are refused first (:func:`check_model_tables`; ``model_run=False``
    for DEM tables in the model's place, e.g. a shorter DEM variant: compared over the common
    time range); ``v_arrest`` is passed to :func:`flow_state` (``dem_flow``). Either side is
    refused when its folder holds the other kind of output (:func:`require_kind`: a model run
    as the DEM), or when a table is damaged (:func:`check_table_values`: a non-finite value, f
    outside [0, 1])."""
    return compare_with_tables(model_dir, dem_dir, out_dir, name, v_arrest, model_run)[0]


def compare_with_tables(model_dir: str | Path, dem_dir: str | Path, out_dir: str | Path, name: str | None = None,
                        v_arrest: float | None = None, model_run: bool = True):
    """:func:`compare`, also giving the tables it read (for figures, without reading them
    again): ``(summary, (dem_ts, dem_prof), (model_ts, model_prof))``."""
    if Path(model_dir).resolve() == Path(dem_dir).resolve():
        raise CompareError(dem_dir, "--dem", "is the --model folder too: a comparison needs two")
    # model_run=False compares two tables of one layout (a DEM variant against another)
    require_kind(model_dir, "--model", ("model",) if model_run else ("dem-analysis", "model"))
    require_kind(dem_dir, "--dem", ("dem-analysis",) if model_run else ("dem-analysis", "model"))
    model_ts, model_prof = read_tables(model_dir)
    dem_ts, dem_prof = read_tables(dem_dir)
    species = species_of(dem_ts, "y_com_")
    missing = [s for s in species if f"y_com_{s}" not in model_ts or f"f_{s}" not in model_prof]
    if missing:
        raise CompareError(Path(model_dir) / "timeseries.csv", f"y_com_{missing[0]}",
                           f"model tables lack species {missing} that the DEM ({dem_dir}) has")
    check_model_tables(model_dir, model_ts, model_prof, dem_ts, dem_prof, species, model_run)
    ts_at, prof_at = model_at_dem(model_ts, model_prof, dem_ts, dem_prof)
    perr = profile_errors(prof_at, dem_prof, dem_ts, model_ts, species)
    summary = {"scene": name or Path(dem_dir).name, "dem_flow": flow_state(dem_ts, v_arrest)}
    if "n_seeds" in dem_ts:
        summary["n_seeds"] = int(dem_ts["n_seeds"].max())
    later = perr[perr["t"] > 0] if (perr["t"] > 0).any() else perr
    for s in species:
        summary[f"rms_f_{s}"] = float(later[f"rms_f_{s}"].mean()) if len(later) else float("nan")
    if "rms_phi" in later:
        summary["rms_phi"] = float(later["rms_phi"].mean()) if len(later) else float("nan")
    summary.update(timeseries_errors(ts_at, dem_ts, species))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ts_at.to_csv(out_dir / "model_at_dem_timeseries.csv", index=False)
    prof_at.to_csv(out_dir / "model_at_dem_profiles.csv", index=False)
    perr.to_csv(out_dir / "profile_errors.csv", index=False)
    pd.DataFrame([summary]).to_csv(out_dir / "summary.csv", index=False)
    with open(out_dir / "errors.json", "w") as fh:
        json.dump({"summary": summary, "profiles": perr.to_dict(orient="records"),
                   "model": str(model_dir), "dem": str(dem_dir)}, fh, indent=2)
    return summary, (dem_ts, dem_prof), (model_ts, model_prof)


def summary_table(compare_dirs: Sequence[str | Path]) -> pd.DataFrame:
    """One row per scene from the ``summary.csv`` of several comparisons.

    Refused: a folder of another kind of output (:func:`require_kind`), a ``summary.csv``
    missing, unreadable or a folder, an infinite or non-numeric error, a scene without a name,
    and the same scene twice (both folders named)."""
    rows, seen = [], {}
    for d in compare_dirs:
        require_kind(d, "COMPARE_DIR", ("compare",))
        path = Path(d) / "summary.csv"
        table = _read_csv(path, "missing (run the comparison first)")
        if "scene" not in table or table.empty:
            raise CompareError(path, "scene", "missing column" if "scene" not in table else "no rows")
        for col in table.columns:
            if col in ("scene", "dem_flow"):
                continue
            values = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
            # NaN: an error the comparison could not compute (no common time); inf or text: damage
            bad = np.isinf(values) | (np.isnan(values) & table[col].notna().to_numpy())
            if bad.any():
                k = int(np.flatnonzero(bad)[0])
                raise CompareError(path, col, f"not a number in row {k + 1}: {table[col].iloc[k]}; the table "
                                   "is damaged")
        for k, scene in enumerate(table["scene"]):
            if pd.isna(scene):
                raise CompareError(path, "scene", f"row {k + 1} names no scene")
            if scene in seen:
                raise CompareError(path, "scene", f"'{scene}' is compared in {seen[scene]} too: the same case twice")
            seen[scene] = path
        rows.append(table)
    return pd.concat(rows, ignore_index=True)


def write_summary(compare_dirs: Sequence[str | Path], out: str | Path) -> pd.DataFrame:
    """``summary.csv`` and a Markdown ``summary.md`` over scenes in ``out``."""
    table = summary_table(compare_dirs)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table.to_csv(out / "summary.csv", index=False)
    cols = list(table.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in table.iterrows():
        lines.append("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in r) + " |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    return table


def formulation_differences(first: pd.DataFrame, second: pd.DataFrame, species: Sequence[str]) -> pd.DataFrame:
    """Largest |y_com,i| difference over time between two model formulations of one case.

    ``second`` is interpolated to the times of ``first``; one row per species present in both.
    """
    rows = []
    for s in species:
        diff = np.abs(np.interp(first["t"], second["t"], second[f"y_com_{s}"]) - first[f"y_com_{s}"])
        rows.append({"species": s, "max_abs_diff_y_com": float(diff.max())})
    return pd.DataFrame(rows, columns=["species", "max_abs_diff_y_com"])


#: error measures of :func:`compare`'s summary that say how far a model is from the DEM
GAP_MEASURES = ("ycom_rms_", "rms_f_", "rms_phi", "phi_avg_rel", "v_avg_rel", "h_rel")


def gap_change(baseline: Mapping, alternative: Mapping) -> pd.DataFrame:
    """How a model option changes each model-DEM error of :func:`compare`'s summaries.

    One row per error measure both summaries hold: the two values and ``ratio`` =
    alternative / baseline (below 1: the option narrows that gap).
    """
    rows = []
    for key, base in baseline.items():
        if key.startswith(GAP_MEASURES) and key in alternative:
            base, alt = float(base), float(alternative[key])
            ratio = alt / base if base else float("nan")
            rows.append({"measure": key, "baseline": base, "alternative": alt, "ratio": ratio})
    return pd.DataFrame(rows, columns=["measure", "baseline", "alternative", "ratio"])


def size_classes(timeseries: pd.DataFrame, species: Sequence[str], diameters: Sequence[float],
                 fractions: Sequence[float]) -> tuple[pd.DataFrame, dict[float, str]]:
    """``y_com`` of each size class: species of one diameter taken together.

    A class's centre of mass is the inventory-weighted mean of its species' (inventories are
    conserved and proportional to the overall fractions), so a quaternary whose two medium
    species have one size compares with the ternary of that size. Returns a table with
    ``t`` and ``y_com_<class>`` and the class names by diameter (``Ma+Mb`` for a merged class).
    """
    classes: dict[float, list[int]] = {}
    for i, d in enumerate(diameters):
        classes.setdefault(float(d), []).append(i)
    out = pd.DataFrame({"t": timeseries["t"]})
    names = {}
    for d, members in classes.items():
        name = "+".join(species[i] for i in members)
        weights = np.array([fractions[i] for i in members], dtype=float)
        cols = np.column_stack([timeseries[f"y_com_{species[i]}"] for i in members])
        out[f"y_com_{name}"] = cols @ weights / weights.sum()
        names[d] = name
    return out, names


def overlay_differences(overlays: Sequence[Mapping], panels: Mapping[str, Mapping]) -> tuple[pd.DataFrame, list[dict]]:
    """Two cases of a scene file drawn together: their y_com by size class and the largest difference.

    ``overlays``: the file's overlays in its order (``name``, ``cases``, ``legend``);
    ``panels``: each case's panel (:func:`analysis.figures.case_panel`). Size classes (species
    of one diameter together: a quaternary that splits the medium species in two compares with
    the ternary) are matched by diameter and named by an unsplit one. Returns the table
    ``pair, first, second, species, max_abs_diff_y_com`` and the pairs for
    :func:`analysis.figures.overlays_figure`.
    """
    pairs, tables = [], []
    for overlay in overlays:
        pair, (a, b) = overlay["name"], overlay["cases"]
        first, second = panels[a], panels[b]
        classes = [size_classes(c["timeseries"], c["species"], c["diameters"], c["fractions"]) for c in (first, second)]
        (first_ts, first_names), (second_ts, second_names) = classes
        diameters = [d for d in first_names if d in second_names]
        common = [second_names[d] if "+" in first_names[d] else first_names[d] for d in diameters]
        first_ts, second_ts = (ts.rename(columns={f"y_com_{names[d]}": f"y_com_{c}" for d, c in zip(diameters, common)})
                               for ts, names in ((first_ts, first_names), (second_ts, second_names)))
        table = formulation_differences(first_ts, second_ts, common)
        tables.append(table.assign(pair=pair, first=a, second=b))
        pairs.append({"label": pair, "names": (a, b), "legend": overlay["legend"], "species": common,
                      "diameters": diameters, "first": first_ts, "second": second_ts,
                      "worst": float(table["max_abs_diff_y_com"].max())})
    return pd.concat(tables)[["pair", "first", "second", "species", "max_abs_diff_y_com"]], pairs
