"""Write the resolved scene of a case (every default filled in, parameter values and provenance).

With a ``parameters`` input (rule refit_scene): the already resolved scene of a DEM case with
the parameter set refitted from this run's DEM (scene.Scene.with_refitted_set). The scene was
validated at DAG time; a refit that breaks it (e.g. moves the angle out of the steady-flow
window) stops here with the same one-line message. scene.write_scene writes all or nothing.
"""

import sys

from scene import SceneError, check_model_run, load_case, load_scene, write_scene

sys.stderr = open(snakemake.log[0], "w")

facts = snakemake.params.facts
try:
    if "parameters" in snakemake.input.keys():
        sc = load_scene(snakemake.input.scene).with_refitted_set(snakemake.input.parameters)
        check_model_run(sc)
    else:
        sc = load_case(snakemake.input.scene, facts["name"], facts["variant"], facts.get("changes"))
except SceneError as exc:
    print(f"error: {exc}", file=sys.stderr)
    sys.exit(2)
print(f"{sc.name}: {sc.parameters.describe()}", file=sys.stderr)
write_scene(sc, snakemake.output[0])
