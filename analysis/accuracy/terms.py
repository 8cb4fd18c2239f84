"""The systematic terms of the error budget that the accuracy study measures and the verdicts
carry: their names, and the no-slip check (the DEM's velocity next to the base against the
model's, which has no slip at ``y = 0``).

One definition of the slip excess (:func:`slip_excess`) serves the verdicts (whether a case
carries the base term, and how much of it) and the accuracy study (which base slips most).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: the systematic terms of the small DEM variant and what each one changes (analysis.verdicts.rules)
SMALL_SCALE_TERMS = {"box": "larger base", "depth": "the paper's depth", "start_shear": "no start-up shear"}
#: the systematic term of the DEM's base: what the least-slipping rougher base changes
#: (:func:`analysis.accuracy.study.base_roughness_term_of`, the no-slip check)
BASE_TERMS = {"slip": "rougher base"}


def base_slip(dem_prof: pd.DataFrame, dem_ts: pd.DataFrame, model_prof_at: pd.DataFrame | None = None) -> pd.DataFrame:
    """The velocity next to the base, DEM and model, at each DEM profile time after ``t = 0``.

    The model has no slip at ``y = 0``; a DEM layer sliding on its base does not satisfy that.
    Per profile time: the lowest bin above the base (``y > 0``), the DEM velocity there and,
    as fractions of the DEM's mass-averaged ``v_avg``, ``slip_fraction`` (DEM) and
    ``model_fraction`` (the no-slip model at the same bin: what shear alone gives there). The
    excess ``slip_fraction - model_fraction`` is what the no-slip assumption leaves out.
    """
    rows = []
    for t, block in dem_prof[dem_prof["t"] > 0].groupby("t", sort=True):
        block = block[block["y"] > 0].sort_values("y")
        if block.empty:
            continue
        first = block.iloc[0]
        v_avg = float(np.interp(t, dem_ts["t"], dem_ts["v_avg"]))
        row = {"t": float(t), "y_first": float(first["y"]), "v_first_dem": float(first["v"]), "v_avg_dem": v_avg,
               "slip_fraction": float(first["v"]) / v_avg if v_avg > 0 else float("nan")}
        if model_prof_at is not None:
            m = model_prof_at[np.isclose(model_prof_at["t"], t) & np.isclose(model_prof_at["y"], first["y"])]
            v_model = float(m["v"].iloc[0]) if len(m) else float("nan")
            row.update(v_first_model=v_model, model_fraction=v_model / v_avg if v_avg > 0 else float("nan"))
        rows.append(row)
    return pd.DataFrame(rows)


def slip_excess(slip: pd.DataFrame) -> float:
    """The slip the no-slip model leaves out over a run, as a fraction of ``v_avg``.

    The largest, over the DEM profile times after ``t = 0``, of the DEM's velocity in the first
    bin above the base minus the model's there (``slip_fraction - model_fraction`` of
    :func:`base_slip`); NaN when no profile time has both.
    """
    if not len(slip):
        return float("nan")
    excess = (slip["slip_fraction"] - slip["model_fraction"]).to_numpy(dtype=float)
    return float(np.nanmax(excess)) if np.any(np.isfinite(excess)) else float("nan")
