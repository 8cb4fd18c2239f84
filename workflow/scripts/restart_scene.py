"""The matched model's scene restarted from the DEM's binned seed-mean state nearest
dem.restart_model_at (analysis.compare.restart_state); the state table is named by its absolute
path, so that the scene reads it from wherever it is loaded."""

import sys
from pathlib import Path

import pandas as pd

from analysis.compare import restart_state
from scene import load_scene, write_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
state, t_near = restart_state(pd.read_csv(inp.dem_timeseries), pd.read_csv(inp.dem_profiles),
                              float(snakemake.params.restart_time))
state.to_csv(out.init, index=False)
# the binned DEM state holds the scene's material, not exactly its fractions in the model's measure
# (int f dxi): rescaled to them, and the log says so (scene.read_init_table)
restarted = sc.with_changes(init={"table": str(Path(out.init).resolve()), "time": t_near, "inventory": "renormalise"})
write_scene(restarted, out.scene)
for note in restarted.notes:
    print(f"{sc.name}: {note}", file=sys.stderr)
print(f"{sc.name}: restarted from the DEM state at t = {t_near:g}", file=sys.stderr)
