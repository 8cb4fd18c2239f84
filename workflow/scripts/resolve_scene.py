"""Write the resolved scene of a case (every default filled in, parameter values and provenance)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from scene import load_scene, write_scene  # noqa: E402

facts = snakemake.params.facts
sc = load_scene(snakemake.input[0], case=facts["name"])
if facts["variant"]:
    sc = sc.at_variant(facts["variant"])
write_scene(sc, snakemake.output[0])
