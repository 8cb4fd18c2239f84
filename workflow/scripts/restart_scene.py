"""The matched model's scene restarted from the DEM's binned seed-mean state nearest
dem.restart_model_at (a time, or the DEM's well-mixed point: analysis.dem.tables.well_mixed_time;
analysis.compare.restart_state); the state table is named by its absolute
path, so that the scene reads it from wherever it is loaded."""

import sys
from pathlib import Path

import pandas as pd

from analysis.compare import restart_state
from analysis.dem.tables import well_mixed_time
from scene import WELL_MIXED, load_scene, write_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
dem_ts = pd.read_csv(inp.dem_timeseries)
at = snakemake.params.restart_time
if at == WELL_MIXED:
    at = well_mixed_time(dem_ts)
    print(f"{sc.name}: the DEM's well-mixed point (species' y_com closest) is t = {at:g}", file=sys.stderr)
state, t_near = restart_state(dem_ts, pd.read_csv(inp.dem_profiles), float(at))
state.to_csv(out.init, index=False)
# the binned DEM state holds the scene's material, not exactly its fractions in the model's measure
# (int f dxi): rescaled to them, and the log says so (scene.read_init_table)
restarted = sc.with_changes(init={"table": str(Path(out.init).resolve()), "time": t_near, "inventory": "renormalise"})
write_scene(restarted, out.scene)
for note in restarted.notes:
    print(f"{sc.name}: {note}", file=sys.stderr)
print(f"{sc.name}: restarted from the DEM state at t = {t_near:g}", file=sys.stderr)
