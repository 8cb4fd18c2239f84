"""Verdicts of one DEM case per observable, its set-up rows and its band figure
(analysis.verdicts.case); where they ran, the verdicts of the model restarted from the DEM's
state and of the transport driven by the DEM's flow beside them (analysis.verdicts.kinematic),
and the y_com figure of the models."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis import figures as fg
from analysis.compare import model_at_dem
from analysis.verdicts.case import judge_case
from analysis.verdicts.rules import COUPLED, KINEMATIC, RESTARTED
from analysis.verdicts.seeds import read_seed_tables
from analysis.verdicts.setup import read_scale_terms
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out, params = snakemake.input, snakemake.output, snakemake.params
sc = load_scene(inp.scene)
tables = {name: pd.read_csv(getattr(inp, name)) for name in (
    "model_timeseries", "band", "band_profiles", "dem_timeseries", "dem_profiles", "numerical", "numerical_profiles",
    # the model at the DEM's times and bins as the comparison computed it (its CSV reads back to the last bit)
    "model_at_dem_timeseries", "model_at_dem_profiles")}
# each seed's tables, written by dem_bin beside the seed means (dem/seeds/<seed>/)
seed_ts, seed_prof = read_seed_tables(Path(inp.dem_timeseries).parent)
dem = dict(dem_ts=tables["dem_timeseries"], dem_prof=tables["dem_profiles"], dem_seed_ts=seed_ts,
           dem_seed_prof=seed_prof, alpha=params.significance, power_=params.power, slip_limit=params.slip_limit)
result = judge_case(
    snakemake.wildcards.case, sc.species_names, sc.diameters,
    model_ts=tables["model_timeseries"], band=tables["band"], band_prof=tables["band_profiles"],
    band_note=json.loads(open(inp.band_facts).read())["note"],
    model_at_dem_ts=tables["model_at_dem_timeseries"], model_at_dem_prof=tables["model_at_dem_profiles"],
    numerical=tables["numerical"], numerical_prof=tables["numerical_profiles"],
    scale_terms=read_scale_terms(inp.scale, params.scale_case) if "scale" in inp.keys() else None,
    model=COUPLED, **dem)
# the other judged models, where they ran: restarted from the DEM's state, driven by the DEM's flow
tables_of, series_of = {}, {}
for prefix, model in (("restart", RESTARTED), ("kinematic", KINEMATIC)):
    if f"{prefix}_timeseries" in inp.keys():
        own = {k: pd.read_csv(getattr(inp, f"{prefix}_{k}"))
               for k in ("timeseries", "profiles", "band", "band_profiles", "numerical", "numerical_profiles")}
        at_ts, at_prof = model_at_dem(own["timeseries"], own["profiles"], tables["dem_timeseries"], tables["dem_profiles"])
        judged = judge_case(
            snakemake.wildcards.case, sc.species_names, sc.diameters, model_ts=own["timeseries"], band=own["band"],
            band_prof=own["band_profiles"], band_note=json.loads(open(getattr(inp, f"{prefix}_band_facts")).read())["note"],
            model_at_dem_ts=at_ts, model_at_dem_prof=at_prof, numerical=own["numerical"],
            numerical_prof=own["numerical_profiles"], model=model, figure=False, **dem)
        tables_of[model], series_of[model] = judged.table, own["timeseries"]
table = pd.concat([result.table, *tables_of.values()], ignore_index=True)
result.slip.to_csv(out.slip, index=False, float_format="%.6g")
table.to_csv(out.table, index=False, float_format="%.6g")
fg.save(result.figure, out.figure[:-4], ["png"])
# y_com of every judged model in one figure: DEM symbols, coupled lines, the other model dashed
# (the transport given the DEM flow where it ran, else the restart)
other = KINEMATIC if KINEMATIC in tables_of else RESTARTED if RESTARTED in tables_of else None
title = f"{snakemake.wildcards.case}: DEM (symbols), coupled model (lines)" + (f", {other} (dashed)" if other else "")
fg.save(fg.ycom_figure(sc.species_names, sc.diameters, tables["dem_timeseries"], tables["model_timeseries"],
                       series_of.get(other), title=title),
        out.models_figure[:-4], ["png"])
print(table[["model", "kind", "observable", "E", "u_val", "t", "detectable", "verdict"]].to_string(), file=sys.stderr)
