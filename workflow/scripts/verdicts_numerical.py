"""The numerical error of the model matched to a DEM case at its grid (the verdicts' u_num):
the same solve at twice the cells and a tenth of the time tolerance, its difference from the
scene's own numerics per output time and at the DEM's profile bins (analysis.verdicts.numerical)."""

import json
import sys
import time

import pandas as pd

from analysis.compare import matched_h_min, model_at_dem
from analysis.verdicts.numerical import numerical_error, refined
from continuum.solver import run
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
dem_ts, dem_prof = pd.read_csv(inp.dem_timeseries), pd.read_csv(inp.dem_profiles)
h_min = matched_h_min(dem_ts, sc.params["phi_max"])      # the same material as the matched model


def tables(scene):
    result = run(scene, h_min=h_min)       # its output times from its own start (a restart: the DEM time)
    timeseries = result.timeseries()
    return timeseries, model_at_dem(timeseries, result.profiles(scene.profile_times()), dem_ts, dem_prof)[1]


start = time.perf_counter()
coarse, fine = tables(sc), tables(refined(sc))
series = numerical_error(coarse[0], fine[0], ("t",))
profiles = numerical_error(coarse[1], fine[1], ("t", "y"))
series.to_csv(out.series, index=False, float_format="%.6g")
profiles.to_csv(out.profiles, index=False, float_format="%.6g")
facts = {"cells": int(sc.model["numerics"]["cells"]), "refined_cells": int(refined(sc).model["numerics"]["cells"]),
         "wall_time_s": time.perf_counter() - start,
         "largest": {c: float(series[c].max()) for c in series.columns if c != "t"}}
open(out.facts, "w").write(json.dumps(facts, indent=1))
print(json.dumps(facts), file=sys.stderr)
