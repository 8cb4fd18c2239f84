"""Run the continuum model of a DEM case: matched to its DEM layer (its scene may restart from the
DEM's state or be driven by the DEM's flow), or with a model option."""

import sys

import pandas as pd

from continuum import run, write_outputs
from scene import load_scene
from analysis.compare import matched_h_min

sys.stderr = open(snakemake.log[0], "w")

sc = load_scene(snakemake.input.scene)
overrides = snakemake.params.get("model_overrides", None)
if overrides:
    sc = sc.with_changes(model={**sc.model, **overrides})
h_min = None
if "dem_timeseries" in snakemake.input.keys():
    # same material as the DEM layer: its flowing solid volume per base area over phi_max
    dem_ts = pd.read_csv(snakemake.input.dem_timeseries)
    h_min = matched_h_min(dem_ts, sc.params["phi_max"])
for note in sc.notes:
    print(f"{sc.name}: {note}", file=sys.stderr)
result = run(sc, h_min=h_min)
write_outputs(result, sc, snakemake.output.run.rsplit("/", 1)[0])
s = result.stats
print(f"{sc.name}: {s['cells']} cells, {s['wall_time_s']:.2f} s, sum f error {s['sum_f_error']:.1e}, "
      f"h_min {h_min if h_min is not None else sc.depth:.4g}", file=sys.stderr)

