"""The one-sigma calibration band of the model matched to a DEM case (continuum.uncertainty):
its timeseries at the model's output times and its profiles at the DEM's bins and profile
times (analysis.compare.model_at_dem, as the comparison evaluates the model), from the same
solves."""

import json
import sys
import time

import pandas as pd

from analysis.compare import model_at_dem
from analysis.compare import matched_h_min
from continuum import uncertainty
from continuum.solver import run
from scene import load_scene
from scene.parameter_sets import read_parameter_set_file

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
fit = read_parameter_set_file(inp.parameter_set).get("fit", {})
# the same material as the DEM layer, as the matched model itself (run_continuum.py)
dem_ts, dem_prof = pd.read_csv(inp.dem_timeseries), pd.read_csv(inp.dem_profiles)
h_min = matched_h_min(dem_ts, sc.params["phi_max"])
cov = uncertainty.fitted_covariance(sc, fit)
start = time.perf_counter()

def tables(scene, **run_kwargs):
    result = run(scene, **run_kwargs)       # its output times from its own start (a restart: the DEM time)
    timeseries = result.timeseries()
    profiles_at_dem = model_at_dem(timeseries, result.profiles(scene.profile_times()), dem_ts, dem_prof)[1]
    return {"timeseries": timeseries, "profiles": profiles_at_dem}

bands = uncertainty.linear_bands(sc, cov, tables, {"timeseries": ("t",), "profiles": ("t", "y")}, h_min=h_min)
band = bands["timeseries"]
wall = time.perf_counter() - start
band.to_csv(out.band, index=False, float_format="%.6g")
bands["profiles"].to_csv(out.profiles, index=False, float_format="%.6g")
facts = {"parameters": list(cov.names), "sd": [float(s) for s in cov.sd],
         "correlation": cov.correlation().tolist() if len(cov.names) else [],
         "note": cov.note, "steps": band.attrs["steps"], "solves": len(cov.names) + 1, "wall_time_s": wall,
         "parameter_set": str(inp.parameter_set)}
open(out.facts, "w").write(json.dumps(facts, indent=1))
print(f"{sc.name}: band from {len(cov.names)} parameters in {wall:.1f} s; {cov.note}", file=sys.stderr)
