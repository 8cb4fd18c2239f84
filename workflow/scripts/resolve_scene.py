"""Write the resolved scene of a case (every default filled in, parameter values and provenance).

With a ``parameters`` input (rule refit_scene): the already resolved scene of a DEM case with
the parameter set refitted from this run's DEM, unless the scene names another set; the
scene's own parameter values still override.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")

from scene import deep_merge, default_parameter_set, load_scene, write_scene  # noqa: E402

facts = snakemake.params.facts
if "parameters" in snakemake.input.keys():
    sc = load_scene(snakemake.input.scene)
    if sc.model["parameter_set"] == default_parameter_set():
        sc = sc.with_parameter_set(snakemake.input.parameters)
else:
    sc = load_scene(snakemake.input.scene, case=facts["name"])
    if facts["variant"]:
        sc = sc.at_variant(facts["variant"])
    if facts.get("changes"):
        # a derived case (accuracy.smk: a second seed, a larger box, a shorter run)
        merged = deep_merge(sc.data, facts["changes"])
        sc = sc.with_changes(**{key: merged[key] for key in facts["changes"]})
print(f"{sc.name}: {sc.parameters.describe()}", file=sys.stderr)
write_scene(sc, snakemake.output[0])
