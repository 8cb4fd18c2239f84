"""How much of a model-vs-DEM difference the DEM's own set-up could explain, and the DEM suite.

:func:`dem_scale_differences` compares the small-scale DEM run of a scene (the reference)
with the same scene in a larger box and with a second seed: the same errors as the
model-vs-DEM comparison (:func:`analysis.compare.compare`, with the variant in the model's
place and the small run as the DEM), over the times both cover, and each run's DEM cost.
Read ``ycom_max_<sp>`` of the larger box as the finite-size part and of the second seed as the
sampling noise of one small run: a model-vs-DEM difference below them is not resolved.

:func:`dem_suite_row` summarises one finished (or failed) DEM run of the stiff suite:
outcome, time step, steps, wall time, conservation of the flowing spheres, bounds of every
``f_i`` over the binned profiles and the final mean velocity.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .compare import compare, read_tables, species_of


def _run_cost(complete_jsons: Sequence[str | Path]) -> dict:
    runs = [json.loads(Path(p).read_text()) for p in complete_jsons]
    return {"seeds": len(runs), "atoms": int(runs[0]["n_atoms"]["flowing"]), "box": runs[0]["box"],
            "dt": float(runs[0]["dt"]), "steps": int(sum(r["end_step"] for r in runs)),
            "dem_wall_time_s": float(sum(r.get("wall_time_s_this_attempt", float("nan")) for r in runs)),
            "ranks": int(runs[0].get("ranks", 1))}


def dem_scale_differences(reference: tuple[str | Path, Sequence[str | Path]],
                          variants: Mapping[str, tuple[str | Path, Sequence[str | Path]]],
                          out_dir: str | Path) -> pd.DataFrame:
    """Differences of each DEM variant from the small-scale reference run, with costs.

    Parameters
    ----------
    reference : (tables_dir, complete_jsons)
        The small-scale case: its ``dem/`` tables directory and its runs' ``complete.json``.
    variants : mapping label -> (tables_dir, complete_jsons)
        E.g. ``{"second seed": ..., "larger box": ...}``.
    out_dir : path
        One comparison folder per variant (``<label>/``, as written by ``compare``).

    Returns
    -------
    DataFrame
        One row per run (the reference first, with its cost and no differences):
        ``label, seeds, atoms, box, dt, steps, dem_wall_time_s, ranks, t_compared`` and the
        comparison's ``ycom_max_<sp>, ycom_rms_<sp>, rms_f_<sp>, v_avg_rel, phi_avg_rel, h_rel``.
    """
    ref_dir, ref_runs = reference
    ref_ts, _ = read_tables(ref_dir)
    rows = [{"label": "small (reference)", **_run_cost(ref_runs), "t_compared": float(ref_ts["t"].max())}]
    out_dir = Path(out_dir)
    for label, (tables, runs) in variants.items():
        ts, _ = read_tables(tables)
        # DEM tables in the model's place, maybe shorter: compared over the common time range
        summary = compare(tables, ref_dir, out_dir / label.replace(" ", "_"), name=label, model_run=False)
        summary.pop("scene", None)
        rows.append({"label": label, **_run_cost(runs), "t_compared": float(min(ts["t"].max(), ref_ts["t"].max())),
                     **summary})
    return pd.DataFrame(rows)


def dem_suite_row(case: str, run_json: str | Path | None, tables_dir: str | Path | None, expected: Mapping | None = None) -> dict:
    """One DEM suite case: outcome, cost, conservation and bounds (module doc).

    ``run_json`` is the run's ``complete.json`` (None or missing: the run failed and the
    row says so, with the reason ``dem.json`` recorded). ``expected`` may give the scene's
    ``contact`` to echo (k_n, restitution).
    """
    row = {"case": case, **({k: expected[k] for k in ("kn", "restitution") if k in expected} if expected else {})}
    if run_json is None or not Path(run_json).is_file():
        return {**row, "outcome": "failed", "message": "no complete.json: LAMMPS did not finish"}
    meta = json.loads(Path(run_json).read_text())
    row.update(outcome="finished" if meta.get("complete") else "failed", message=meta.get("error", ""),
               dt=float(meta["dt"]), steps=int(meta["end_step"]),
               wall_time_s=float(meta.get("wall_time_s_this_attempt", float("nan"))),
               atoms=int(meta["n_atoms"]["flowing"]))
    if tables_dir is not None:
        ts, prof = read_tables(tables_dir)
        if "n_flowing" in ts:
            n = ts["n_flowing"].to_numpy(dtype=float)
            row["flowing_lost"] = int(np.max(np.abs(n - row["atoms"])))
        for sp in species_of(prof, "f_"):
            f = prof[f"f_{sp}"].to_numpy(dtype=float)
            f = f[np.isfinite(f)]
            row[f"f_min_{sp}"], row[f"f_max_{sp}"] = (float(f.min()), float(f.max())) if f.size else (np.nan, np.nan)
        row["v_avg_end"] = float(ts["v_avg"].iloc[-1])
        row["phi_avg_end"] = float(ts["phi_avg"].iloc[-1])
    return row
