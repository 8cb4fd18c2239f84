"""Verdicts of one DEM case per observable, its set-up rows and its band figure (analysis.verdicts.case)."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis import figures as fg
from analysis.verdicts.case import judge_case
from analysis.verdicts.seeds import read_seed_tables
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
result = judge_case(
    snakemake.wildcards.case, sc.species_names, sc.diameters,
    model_ts=tables["model_timeseries"], band=tables["band"], band_prof=tables["band_profiles"],
    band_note=json.loads(open(inp.band_facts).read())["note"],
    dem_ts=tables["dem_timeseries"], dem_prof=tables["dem_profiles"], dem_seed_ts=seed_ts, dem_seed_prof=seed_prof,
    model_at_dem_ts=tables["model_at_dem_timeseries"], model_at_dem_prof=tables["model_at_dem_profiles"],
    numerical=tables["numerical"], numerical_prof=tables["numerical_profiles"],
    scale_terms=pd.read_csv(inp.scale) if "scale" in inp.keys() else None, scale_case=params.scale_case,
    base_terms=pd.read_csv(inp.base) if "base" in inp.keys() else None, base_case=params.base_case,
    alpha=params.significance, power_=params.power, slip_threshold=params.slip_threshold)
result.slip.to_csv(out.slip, index=False, float_format="%.6g")
result.table.to_csv(out.table, index=False, float_format="%.6g")
fg.save(result.figure, out.figure[:-4], ["png"])
print(result.table[["kind", "observable", "E", "u_val", "t", "detectable", "verdict"]].to_string(), file=sys.stderr)
