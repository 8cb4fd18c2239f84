"""The mutation table of one DEM case: the matched model (or the model restarted from the DEM's
state: params.judged "restart") rerun with injected errors (analysis.verdicts.mutations.MUTATIONS)
judged against the same DEM as the unperturbed rerun, and how often the unperturbed model agrees
with synthetic DEM made from itself plus the measured seed noise."""

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.compare import matched_h_min, model_at_dem
from analysis.verdicts import mutations as mut
from analysis.verdicts.case import judge_case
from analysis.verdicts.rules import COUPLED, RESTARTED, compared_observables, seed_matrix
from analysis.verdicts.seeds import read_seed_tables
from analysis.verdicts.setup import read_scale_terms
from continuum.solver import run
from scene import load_scene
from scene.parameter_sets import read_parameter_set_file

sys.stderr = open(snakemake.log[0], "w")

inp, out, params = snakemake.input, snakemake.output, snakemake.params
case = snakemake.wildcards.case
sc = load_scene(inp.scene)
JUDGED = {"coupled": COUPLED, "restart": RESTARTED}[params.judged]
fit = read_parameter_set_file(inp.parameter_set).get("fit", {})
tables = {name: pd.read_csv(getattr(inp, name)) for name in (
    "band", "band_profiles", "dem_timeseries", "dem_profiles", "numerical", "numerical_profiles")}
dem_ts, dem_prof = tables["dem_timeseries"], tables["dem_profiles"]
seed_ts, seed_prof = read_seed_tables(Path(inp.dem_timeseries).parent)
h_min = matched_h_min(dem_ts, sc.params["phi_max"])      # the same material as the matched model
common = dict(band=tables["band"], band_prof=tables["band_profiles"], band_note="", dem_ts=dem_ts, dem_prof=dem_prof,
              dem_seed_ts=seed_ts, dem_seed_prof=seed_prof, numerical=tables["numerical"],
              numerical_prof=tables["numerical_profiles"],
              scale_terms=read_scale_terms(inp.scale, params.scale_case) if "scale" in inp.keys() else None,
              alpha=params.significance, power_=params.power, slip_limit=params.slip_limit, figure=False)


def verdicts_of(values):
    """The verdict table of the matched model rerun with ``values`` changed (the band's way)."""
    scene = sc.with_changes(model={**sc.model, **values}) if values else sc
    result = run(scene, h_min=h_min)          # from the scene's start: t = 0, or its restart
    ts = result.timeseries()
    at, prof_at = model_at_dem(ts, result.profiles(scene.profile_times()), dem_ts, dem_prof)
    return judge_case(case, sc.species_names, sc.diameters, model_ts=ts, model_at_dem_ts=at,
                      model_at_dem_prof=prof_at, model=JUDGED, **common).table, at


unperturbed, at = verdicts_of({})
changed = mut.mutated_values(sc.params, mut.fit_sds(fit))
table = mut.flip_table(unperturbed, {name: verdicts_of(values)[0] for name, values in changed.items()})
# the other half: the unperturbed model against synthetic DEM of itself plus the seed noise
agreement = {}
if seed_ts is not None:
    times = at["t"].to_numpy(dtype=float)
    band_at = tables["band"].set_index(tables["band"]["t"].round(9))
    for obs in compared_observables(at, seed_ts[0]):
        seeds = seed_matrix(seed_ts, times, obs)
        ok = np.all(np.isfinite(seeds), axis=0)
        u_input = float(np.mean(np.interp(times[ok], tables["band"]["t"], tables["band"][obs])))
        agreement[obs] = mut.null_agreement(at[obs].to_numpy(dtype=float)[ok], seeds[:, ok], alpha=params.significance,
                                            u_input=u_input, draws=4000, rng=np.random.default_rng(1))
table["null_agreement"] = table["observable"].map(agreement)
table["changed"] = table["perturbation"].map({k: json.dumps(v) for k, v in changed.items()})
table.to_csv(out.table, index=False, float_format="%.6g")
print(table.to_string(), file=sys.stderr)
