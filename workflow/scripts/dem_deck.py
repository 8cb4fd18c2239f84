"""Write the LAMMPS deck of one seed of a DEM case."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")

from lammps_inputs import build_deck  # noqa: E402
from scene import load_scene  # noqa: E402

sc = load_scene(snakemake.input.scene)
workdir = Path(snakemake.output.deck).parent
info = build_deck(sc, int(snakemake.wildcards.seed), workdir)
print(f"{workdir}: {info.n_flowing} flowing spheres {info.counts}, dt = {info.dt:.6g} "
      f"(shortest collision time {info.collision_time:.6g}), {info.end_step} steps after the tilt", file=sys.stderr)
