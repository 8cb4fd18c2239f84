"""Verdicts of one DEM case per observable, and its band figure (analysis.verdicts.rules)."""

import json
import sys

import numpy as np
import pandas as pd

from analysis import figures as fg
from analysis.verdicts import rules as vd
from analysis.verdicts.report import band_figure
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
model_ts, band, dem_ts, dem_prof = (pd.read_csv(p) for p in (
    inp.model_timeseries, inp.band, inp.dem_timeseries, inp.dem_profiles))
# the model at the DEM's times and bins as the comparison computed it (analysis.compare.model_at_dem;
# its CSV reads back to the last bit)
at_dem, prof_at = (pd.read_csv(p) for p in (inp.model_at_dem_timeseries, inp.model_at_dem_profiles))
dem_ts = dem_ts.set_index(dem_ts["t"].round(9)).loc[at_dem["t"].round(9)].reset_index(drop=True)
band_at = pd.DataFrame({"t": at_dem["t"], **{c: np.interp(at_dem["t"], band["t"], band[c])
                                              for c in band.columns if c != "t"}})
band_prof = pd.read_csv(inp.band_profiles)
observables = vd.compared_observables(at_dem, dem_ts)
# the small-scale terms, each measured once (the DEM scale study) and carried separately; all
# NaN (not measured) where the study does not cover this case
no_terms = pd.DataFrame(columns=["observable", "value", "unit", "term"])
terms = pd.read_csv(inp.scale) if "scale" in inp.keys() else no_terms
systematic = vd.small_scale_systematics(terms, dem_ts, observables)
# the model's no-slip base against the DEM's: the largest excess over the run, per case; where
# it is above the threshold, the no-slip check's measured base term joins the budget
slip = vd.base_slip(dem_prof, dem_ts, prof_at)
slip.to_csv(out.slip, index=False, float_format="%.6g")
excess = (slip["slip_fraction"] - slip["model_fraction"]).to_numpy() if len(slip) else np.array([np.nan])
slip_excess = float(np.nanmax(excess))
base_note = ""
if "base" in inp.keys():
    base_terms, base_note = vd.base_slip_systematics(pd.read_csv(inp.base), dem_ts, observables, slip_excess,
                                                     snakemake.params.slip_threshold)
    systematic.update(base_terms)
table = vd.case_verdicts(snakemake.wildcards.case, at_dem, dem_ts, band_at, systematic, observables,
                         threshold=snakemake.params.threshold)
if base_note:
    table["note"] = ["; ".join(filter(None, [n, base_note])) for n in table["note"]]
# the concentration profiles at the last profile time (the steady profiles of a long run)
table = pd.concat([table, vd.profile_verdicts(snakemake.wildcards.case, prof_at, dem_prof, dem_ts,
                                             band_prof,
                                             threshold=snakemake.params.threshold)], ignore_index=True)
table["base_slip_fraction"] = float(np.nanmax(slip["slip_fraction"])) if len(slip) else float("nan")
table["base_slip_excess"] = slip_excess
band_note = json.loads(open(inp.band_facts).read())["note"]
if band_note:
    table["note"] = [f"{n}; calibration band: {band_note}" if n else f"calibration band: {band_note}" for n in table["note"]]
table.to_csv(out.table, index=False, float_format="%.6g")
fig = band_figure(sc.species_names, sc.diameters, dem_ts, model_ts, band, title=snakemake.wildcards.case,
                  dem_prof=dem_prof, model_prof_at=prof_at, band_prof=band_prof)
fg.save(fig, out.figure[:-4], ["png"])
print(table[["observable", "difference_rms", "sigma", "z", "verdict"]].to_string(), file=sys.stderr)
