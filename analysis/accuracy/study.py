"""How much of a model-vs-DEM difference the DEM's own set-up could explain, and the DEM suite.

:func:`dem_scale_differences` compares the small-scale DEM run of a scene (the reference)
with the same scene in a larger box and with a second seed: the same errors as the
model-vs-DEM comparison (:func:`analysis.compare.compare`, with the variant in the model's
place and the small run as the DEM), over the times both cover, and each run's DEM cost.
Read ``ycom_max_<sp>`` of the larger box as the finite-size part and of the second seed as the
sampling noise of one small run: a model-vs-DEM difference below them is not resolved.

:func:`small_scale_terms` turns the scale study into the verdicts' systematic terms: for each
change of the small set-up (a larger base, the paper's depth, no start-up shear) how much the
*model-minus-DEM difference* changes, each variant against its own baseline run, with the model
matched to every run. The model carries what the depth or the start-up shear change in the
physics (a deeper layer segregates more slowly); what is left is what the small set-up does to
the comparison. y_com terms in d_s, ``v_avg``, ``phi_avg``, ``h`` as the change of the relative
difference (a verdict multiplies them by its own case's level).

:func:`base_study` measures what each base (its spheres' size, its thickness) does to the DEM's
slip at the base, which the no-slip model leaves out, to the DEM's flow speed and to the
model-vs-DEM difference, for each core scene, with each run's cost.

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

from analysis.compare import compare, model_at_dem, read_tables, rms, species_of

from .terms import SMALL_SCALE_TERMS, base_slip, seed_standard_error, slip_excess, slip_excess_noise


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


def model_minus_dem(dem_dir: str | Path, model_dir: str | Path) -> pd.DataFrame:
    """``model - DEM`` of every timeseries observable at the DEM's times (index rounded to 1e-9),
    with the DEM level (``dem_<obs>``) and, from several seeds, the seed sd and count."""
    dem_ts, dem_prof = read_tables(dem_dir)
    model_ts, model_prof = read_tables(model_dir)
    at, _ = model_at_dem(model_ts, model_prof, dem_ts, dem_prof)
    return _minus(at, dem_ts)


def _minus(at: pd.DataFrame, dem_ts: pd.DataFrame) -> pd.DataFrame:
    """:func:`model_minus_dem`'s table from the model at the DEM's times and the DEM's timeseries."""
    dem = dem_ts.set_index(dem_ts["t"].round(9))
    at = at.set_index(at["t"].round(9))
    cols = [c for c in at.columns if c != "t" and c in dem.columns and not c.endswith("_sd")]
    times = at.index.intersection(dem.index)
    out = pd.DataFrame({c: at.loc[times, c] - dem.loc[times, c] for c in cols})
    out["n_seeds"] = dem.loc[times, "n_seeds"] if "n_seeds" in dem else 1
    for c in cols:
        out[f"dem_{c}"] = dem.loc[times, c]
        if f"{c}_sd" in dem and out["n_seeds"].max() >= 2:
            out[f"sd_{c}"] = dem.loc[times, f"{c}_sd"]
    return out


def _seed_noise(var: pd.DataFrame, base: pd.DataFrame, obs: str, times,
                fallback: pd.DataFrame | None = None) -> np.ndarray:
    """One-sigma seed noise of ``var - base`` at ``times``: each run's standard error
    (``sd / sqrt(n_seeds)``), a one-seed run taking the seed sd of the other run, else of
    ``fallback`` (a several-seed run of the same scene: an estimate, since size and depth
    change the noise); NaN where no run has several seeds."""
    sds = [t.loc[times, f"sd_{obs}"].to_numpy(dtype=float) if f"sd_{obs}" in t else None for t in (var, base)]
    if fallback is not None and f"sd_{obs}" in fallback:
        spare = fallback[f"sd_{obs}"].reindex(times).to_numpy(dtype=float)
    else:
        spare = None
    parts = []
    for i, t in enumerate((var, base)):
        sd = next((x for x in (sds[i], sds[1 - i], spare) if x is not None), None)
        if sd is None:
            return np.full(len(times), np.nan)
        parts.append(sd / np.sqrt(t.loc[times, "n_seeds"].to_numpy(dtype=float)))
    return np.hypot(*parts)


def small_scale_terms(runs: Mapping[str, tuple[str | Path, str | Path]],
                      variants: Sequence[tuple[str, str, str]], t_min: float = 0.0,
                      flowing_v_avg: float = 0.1) -> pd.DataFrame:
    """The change of the model-minus-DEM difference that each set-up change makes (module doc).

    Parameters
    ----------
    runs : mapping label -> (dem_tables_dir, model_tables_dir)
        Every run of the study (the small reference and its variants), each with the model
        matched to it.
    variants : sequence of (term, variant_label, baseline_label)
        ``term`` one of :data:`SMALL_SCALE_TERMS`; the variant against its baseline run
        (e.g. ``("start_shear", "paper depth, no start-up shear", "paper depth")``).
    t_min : float
        Only times ``t >= t_min`` (both runs, in sqrt(d_s/g)) are compared.
    flowing_v_avg : float
        A variant whose last ``v_avg`` is below this (sqrt(g d_s)) did not flow: its term is
        not measured (NaN) and the note says so (the start-up shear is then needed).

    Returns
    -------
    DataFrame
        One row per term and observable: ``term, variant, baseline, observable, value, unit``
        (``d_s`` for y_com; ``relative`` for the others: the RMS change of the difference over
        each run's own RMS DEM level), ``effect`` (the same change's time mean, signed: variant
        minus baseline), ``seeds_variant``, ``seeds_baseline`` (each side's DEM seeds), ``noise`` (the RMS seed noise the change itself carries, :func:`_seed_noise`),
        ``resolved`` (value above twice that noise), ``t_compared`` (the last common time) and
        ``note``.
    """
    return small_scale_terms_of({label: model_minus_dem(*dirs) for label, dirs in runs.items()},
                                variants, t_min, flowing_v_avg)


def small_scale_terms_of(tables: Mapping[str, pd.DataFrame], variants: Sequence[tuple[str, str, str]],
                         t_min: float = 0.0, flowing_v_avg: float = 0.1) -> pd.DataFrame:
    """:func:`small_scale_terms` from each run's :func:`model_minus_dem` table (already read,
    e.g. for a figure of the same differences)."""
    rows = []
    # the seed spread of one-seed pairs: from the first run with several seeds (the reference)
    fallback = next((t for t in tables.values() if any(c.startswith("sd_") for c in t.columns)), None)
    for term, label, baseline in variants:
        if term not in SMALL_SCALE_TERMS:
            raise ValueError(f"unknown systematic term {term!r}; known: {sorted(SMALL_SCALE_TERMS)}")
        var, base = tables[label], tables[baseline]
        times = var.index.intersection(base.index)
        times = times[times >= t_min - 1e-9]
        flowing = "dem_v_avg" in var and float(var["dem_v_avg"].iloc[-1]) >= flowing_v_avg
        observables = [c for c in var.columns if c in base.columns
                       and not c.startswith(("dem_", "sd_")) and c != "n_seeds"]
        for obs in observables:
            row = {"term": term, "variant": label, "baseline": baseline, "observable": obs,
                   "unit": "d_s" if obs.startswith("y_com_") else "relative",
                   "t_compared": float(times.max()) if len(times) else float("nan"), "note": ""}
            if not len(times):
                rows.append({**row, "value": np.nan, "effect": np.nan, "noise": np.nan, "resolved": False,
                             "note": "no common times"})
                continue
            # relative observables: each run's difference over its own DEM level (a deeper layer
            # flows faster; what matters is the model's relative error)
            scales = [rms(t.loc[times, f"dem_{obs}"].to_numpy(dtype=float)) if row["unit"] == "relative" else 1.0
                      for t in (var, base)]
            change = (var.loc[times, obs] / scales[0] - base.loc[times, obs] / scales[1]).to_numpy(dtype=float)
            value, effect = rms(change), float(np.mean(change))      # effect: signed, what the verdicts use
            noise = rms(_seed_noise(var, base, obs, times, fallback)) / scales[1]
            if not flowing:
                value = effect = np.nan
                row["note"] = f"{label}: the layer did not flow (v_avg < {flowing_v_avg:g} sqrt(g d_s))"
            rows.append({**row, "value": float(value), "effect": float(effect), "noise": float(noise),
                         "seeds_variant": int(var["n_seeds"].min()), "seeds_baseline": int(base["n_seeds"].min()),
                         "resolved": bool(np.isfinite(value) and np.isfinite(noise) and value > 2 * noise)})
    return pd.DataFrame(rows)


def base_roughness_effects_of(tables: Mapping[str, tuple], bases: Mapping[str, Mapping[str, float]],
                              seeds: Mapping[str, Sequence[tuple]] | None = None) -> pd.DataFrame:
    """What each DEM base does to the slip there and to the comparison, one row per run of a scene.

    Parameters
    ----------
    tables : mapping label -> ((dem_ts, dem_prof), (model_ts, model_prof))
        The scene's run on its own base first, then the same scene on other bases, each
        with the model matched to it (the model has no slip at y = 0 whatever the base).
    bases : mapping label -> {"d": ..., "layers": ...}
        Each run's ``dem.base_roughness``.
    seeds : mapping label -> [(dem_ts, dem_prof), ...], optional
        Each run's seeds' own tables (``dem/seeds/<k>/``), for the seed noise.

    Returns
    -------
    DataFrame
        ``label, base_d, base_layers, t_compared``; ``slip_fraction_mean``/``_max`` (the DEM
        velocity of the first bin above the base over its surface velocity, over the profile times
        after t = 0, :func:`analysis.accuracy.terms.base_slip`), ``model_fraction_mean`` (the no-slip
        model's at that bin over its own surface velocity: what shear alone gives there), ``slip_excess`` (the largest excess of
        the DEM's fraction over the model's, :func:`analysis.accuracy.terms.slip_excess`, as the
        verdicts take it);
        the comparison over the common times: ``v_avg_rel`` (RMS of model minus DEM over the
        RMS DEM level), ``v_avg_dem`` (the DEM's mean v_avg, sqrt(g d_s)) and ``ycom_rms_<sp>`` (d_s);
        ``slip_excess_noise`` and ``v_avg_dem_noise``: their one-sigma seed noise (the standard
        error over the run's seeds; NaN with one seed).
    """
    t_common = min(min(d[0]["t"].max(), m[0]["t"].max()) for d, m in tables.values())
    rows = []
    for label, (dem_tables, model_tables) in tables.items():
        dem_ts, at, slip, prof_at = slip_of_run(dem_tables, model_tables, t_common)
        dem = dem_ts.set_index(dem_ts["t"].round(9)).loc[at["t"].round(9)]
        seed_pairs = (seeds or {}).get(label, ())
        seed_ts = [up_to_time(ts, t_common) for ts, _ in seed_pairs]
        seed_prof = [up_to_time(prof, t_common) for _, prof in seed_pairs]
        seed_v = [float(ts.set_index(ts["t"].round(9)).loc[at["t"].round(9), "v_avg"].mean()) for ts in seed_ts]
        row = {"label": label, "base_d": float(bases[label]["d"]), "base_layers": float(bases[label]["layers"]),
               "t_compared": float(t_common),
               "slip_fraction_mean": float(slip["slip_fraction"].mean()) if len(slip) else np.nan,
               "slip_fraction_max": float(slip["slip_fraction"].max()) if len(slip) else np.nan,
               "model_fraction_mean": float(slip["model_fraction"].mean()) if len(slip) else np.nan,
               "slip_excess": slip_excess(slip),
               "slip_excess_noise": slip_excess_noise(seed_prof, seed_ts, prof_at),
               "v_avg_dem_noise": seed_standard_error(seed_v)}
        row["v_avg_rel"] = rms(at["v_avg"].to_numpy() - dem["v_avg"].to_numpy()) / rms(dem["v_avg"].to_numpy())
        row["v_avg_dem"] = float(dem["v_avg"].mean())
        for c in [c for c in at.columns if c.startswith("y_com_")]:
            row[f"ycom_rms_{c[6:]}"] = rms(at[c].to_numpy() - dem[c].to_numpy())
        rows.append(row)
    return pd.DataFrame(rows)


def base_study(scenes: Mapping[str, Mapping[str, tuple]], bases: Mapping[str, Mapping[str, Mapping[str, float]]],
               costs: Mapping[str, Mapping[str, Sequence[str | Path]]], slip_limit: float,
               seeds: Mapping[str, Mapping[str, Sequence[tuple]]] | None = None) -> pd.DataFrame:
    """The base study: every scene on its own base and on the study's other bases (one row each).

    Parameters
    ----------
    scenes : mapping scene -> {label: ((dem_ts, dem_prof), (model_ts, model_prof))}
        Per scene its runs, its own base's first (:func:`base_roughness_effects_of`; compared over
        the times all of the scene's runs cover).
    bases : mapping scene -> {label: {"d", "layers"}}
        Each run's ``dem.base_roughness``.
    costs : mapping scene -> {label: complete.json paths}
        Each run's seeds.
    slip_limit : float
        ``verdicts.slip_limit`` (fraction of the surface velocity).
    seeds : mapping scene -> {label: [(dem_ts, dem_prof), ...]}, optional
        Each run's seeds' own tables (their noise columns: :func:`base_roughness_effects_of`).

    Returns
    -------
    DataFrame
        :func:`base_roughness_effects_of`'s columns and ``scene``, ``own_base`` (the scene's own
        run), ``within_limit`` (``slip_excess <= slip_limit``), ``v_avg_dem_change`` (the DEM's
        mean v_avg over the own base's, minus 1), ``seeds``, ``base_spheres`` and
        ``dem_s_per_time`` (DEM wall seconds per unit time per seed, settling included).
    """
    parts = []
    for scene, tables in scenes.items():
        table = base_roughness_effects_of(tables, bases[scene], (seeds or {}).get(scene))
        table.insert(0, "scene", scene)
        table.insert(2, "own_base", [k == 0 for k in range(len(table))])
        table["within_limit"] = table["slip_excess"] <= slip_limit
        table["v_avg_dem_change"] = table["v_avg_dem"] / table["v_avg_dem"].iloc[0] - 1.0
        runs = [[json.loads(Path(p).read_text()) for p in costs[scene][label]] for label in table["label"]]
        table["seeds"] = [len(r) for r in runs]
        table["base_spheres"] = [int(r[0]["n_atoms"]["base"]) for r in runs]
        table["dem_s_per_time"] = [float(np.mean([x["wall_time_s_this_attempt"] / x["t_end"] for x in r]))
                                   for r in runs]
        parts.append(table)
    return pd.concat(parts, ignore_index=True)


def slip_of_run(dem: tuple[pd.DataFrame, pd.DataFrame], model: tuple[pd.DataFrame, pd.DataFrame],
                t_max: float) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """A run up to ``t_max``: the DEM's timeseries, the model at its times, the slip at its
    base (:func:`analysis.accuracy.terms.base_slip`) and the model's profiles at the DEM's
    profile times, from ``(timeseries, profiles)`` of both."""
    (dem_ts, dem_prof), (model_ts, model_prof) = dem, model
    dem_ts, dem_prof = up_to_time(dem_ts, t_max), up_to_time(dem_prof, t_max)
    at, prof_at = model_at_dem(model_ts, model_prof, dem_ts, dem_prof)
    return dem_ts, at, base_slip(dem_prof, dem_ts, prof_at), prof_at


def up_to_time(table: pd.DataFrame, t_max: float) -> pd.DataFrame:
    """The rows of a table at times up to ``t_max`` (within round-off)."""
    return table[table["t"] <= t_max + 1e-9]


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
