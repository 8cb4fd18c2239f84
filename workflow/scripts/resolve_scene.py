"""Write the resolved scene of a case (every default filled in, parameter values and provenance).

With a ``parameters`` input (rule refit_scene): the already resolved scene of a DEM case with
the parameter set refitted from this run's DEM (scene.Scene.with_refitted_set).
"""

import sys

sys.stderr = open(snakemake.log[0], "w")

from scene import load_case, load_scene, write_scene  # noqa: E402

facts = snakemake.params.facts
if "parameters" in snakemake.input.keys():
    sc = load_scene(snakemake.input.scene).with_refitted_set(snakemake.input.parameters)
else:
    sc = load_case(snakemake.input.scene, facts["name"], facts["variant"], facts.get("changes"))
print(f"{sc.name}: {sc.parameters.describe()}", file=sys.stderr)
write_scene(sc, snakemake.output[0])
