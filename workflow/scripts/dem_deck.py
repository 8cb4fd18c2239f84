"""Write the LAMMPS deck of one seed of a DEM case."""

import sys
from pathlib import Path

from lammps_inputs.deck import plan_deck, write_deck
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

sc = load_scene(snakemake.input.scene)
workdir = Path(snakemake.output.deck).parent
# a shared settled bed (calibration chutes of one composition), or None: the run settles itself
bed = snakemake.params.bed
info = write_deck(plan_deck(sc, int(snakemake.wildcards.seed)), workdir, bed=bed)
print(f"{workdir}: {info.n_flowing} flowing spheres {info.counts}, dt = {info.dt:.6g} "
      f"(shortest collision time {info.collision_time:.6g}), {info.end_step} steps after the tilt"
      f"{f', starting from the settled bed {bed}' if bed else ''}", file=sys.stderr)
if info.kept_run:
    print(f"{workdir}: the same deck as before: its run is kept (resumed or reused by dem_run)",
          file=sys.stderr)
