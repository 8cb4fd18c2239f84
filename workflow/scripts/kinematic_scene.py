"""The matched model's scene with its species transport driven by the DEM's own flow
(model.velocity: given; the flow table named by its absolute path, so that the scene reads it
from wherever it is loaded)."""

import sys
from pathlib import Path

from scene import load_scene, write_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
kinematic = sc.with_changes(model={**sc.model, "velocity": "given", "given_flow": str(Path(inp.flow).resolve())})
write_scene(kinematic, out.scene)
print(f"{sc.name}: transport given the DEM flow {inp.flow}", file=sys.stderr)
