"""Write the resolved shear scene of a case (every default, the derived wall velocity and t_end)."""

import sys

from scene import SceneError, load_scene, write_scene

sys.stderr = open(snakemake.log[0], "w")

facts = snakemake.params.facts
try:
    sc = load_scene(snakemake.input.scene, case=facts["name"])
except SceneError as exc:
    print(f"error: {exc}", file=sys.stderr)
    sys.exit(2)
cell = sc.shear
print(f"{sc.name}: V = {cell.velocity:.6g}, t_end = {cell.t_end:.6g}, target I = {cell.target_I:g}", file=sys.stderr)
write_scene(sc, snakemake.output.scene)
