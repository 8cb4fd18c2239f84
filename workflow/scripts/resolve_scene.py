"""Write the resolved scene of a case (every default filled in, parameter values and provenance)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from scene import default_parameter_set, load_scene, write_scene  # noqa: E402

facts = snakemake.params.facts
sc = load_scene(snakemake.input.scene, case=facts["name"])
if facts["variant"]:
    sc = sc.at_variant(facts["variant"])
if "parameters" in snakemake.input.keys() and sc.model["parameter_set"] == default_parameter_set():
    # the default run's DEM comparisons use the set refitted from this run's own DEM; a scene
    # that names another set keeps it, and a scene's own values still override
    sc = sc.with_parameter_set(snakemake.input.parameters)
print(f"{sc.name}: {sc.parameters.describe()}", file=sys.stderr)
write_scene(sc, snakemake.output[0])
