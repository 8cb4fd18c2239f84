"""The systematic terms of the error budget that the accuracy study measures and the verdicts
carry: their names, and the slip at the base (the DEM's velocity next to the base against the
model's, which has no slip at ``y = 0``, each as a fraction of its surface velocity).

One definition of the slip excess (:func:`slip_excess`) serves the verdicts (the slip limit:
whether a case's flow gets a verdict) and the base study (how much each base slips).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: the systematic terms of the small DEM variant and what each one changes (analysis.verdicts.rules)
SMALL_SCALE_TERMS = {"box": "larger base", "depth": "the paper's depth", "start_shear": "no start-up shear"}


def surface_velocity(block: pd.DataFrame, h: float) -> float:
    """The surface velocity of one profile: the largest bin velocity below the layer height ``h``
    (a chute's velocity grows towards its surface; NaN where no bin lies below ``h``)."""
    inside = block[(block["y"] > 0) & (block["y"] < h)]["v"].to_numpy(dtype=float)
    inside = inside[np.isfinite(inside)]
    return float(inside.max()) if inside.size else float("nan")


def base_slip(dem_prof: pd.DataFrame, dem_ts: pd.DataFrame, model_prof_at: pd.DataFrame | None = None) -> pd.DataFrame:
    """The velocity next to the base, DEM and model, at each DEM profile time after ``t = 0``.

    The model has no slip at ``y = 0``; a DEM layer sliding on its base does not satisfy that.
    Per profile time: the lowest bin above the base (``y > 0``), the DEM velocity there and,
    as fractions of the surface velocity (:func:`surface_velocity`, each of its own profile
    below the DEM's layer height), ``slip_fraction`` (DEM) and ``model_fraction`` (the no-slip
    model at the same bin: what shear alone gives there). The excess ``slip_fraction -
    model_fraction`` is the slip the no-slip assumption leaves out (:func:`slip_excess`);
    fractions of each one's surface velocity compare the profiles' shapes, whatever their speeds.
    """
    rows = []
    for t, block in dem_prof[dem_prof["t"] > 0].groupby("t", sort=True):
        block = block[block["y"] > 0].sort_values("y")
        if block.empty:
            continue
        first = block.iloc[0]
        h = float(np.interp(t, dem_ts["t"], dem_ts["h"]))
        v_surface = surface_velocity(block, h)
        row = {"t": float(t), "y_first": float(first["y"]), "v_first_dem": float(first["v"]),
               "v_surface_dem": v_surface,
               "slip_fraction": float(first["v"]) / v_surface if v_surface > 0 else float("nan")}
        if model_prof_at is not None:
            m = model_prof_at[np.isclose(model_prof_at["t"], t)]
            at_first = m[np.isclose(m["y"], first["y"])]
            v_model = float(at_first["v"].iloc[0]) if len(at_first) else float("nan")
            v_surface_model = surface_velocity(m, h)
            row.update(v_first_model=v_model, v_surface_model=v_surface_model,
                       model_fraction=v_model / v_surface_model if v_surface_model > 0 else float("nan"))
        rows.append(row)
    return pd.DataFrame(rows)


def slip_excess(slip: pd.DataFrame) -> float:
    """The slip the no-slip model leaves out over a run, as a fraction of the surface velocity.

    The largest, over the DEM profile times after ``t = 0``, of the DEM's velocity in the first
    bin above the base over its surface velocity minus the model's (``slip_fraction -
    model_fraction`` of :func:`base_slip`); NaN when no profile time has both.
    """
    if not len(slip) or "model_fraction" not in slip:
        return float("nan")
    excess = (slip["slip_fraction"] - slip["model_fraction"]).to_numpy(dtype=float)
    return float(np.nanmax(excess)) if np.any(np.isfinite(excess)) else float("nan")


def slip_excess_noise(seed_profiles, seed_timeseries, model_prof_at: pd.DataFrame) -> float:
    """One-sigma seed noise of the seed mean's :func:`slip_excess`: the standard error of each
    seed's own slip excess against the same model profiles; NaN with fewer than two seeds."""
    return seed_standard_error([slip_excess(base_slip(prof, ts, model_prof_at))
                                for prof, ts in zip(seed_profiles, seed_timeseries)])


def seed_standard_error(per_seed) -> float:
    """The standard error of a seed mean from each seed's own value; NaN with fewer than two
    seeds or a value missing."""
    values = np.asarray(per_seed, dtype=float)
    if values.size < 2 or not np.all(np.isfinite(values)):
        return float("nan")
    return float(values.std(ddof=1) / np.sqrt(values.size))
