"""Write the LAMMPS deck of one seed of a DEM case."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

from lammps_inputs.deck import plan_deck, write_deck  # noqa: E402
from scene import load_scene  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

sc = load_scene(snakemake.input.scene)
workdir = Path(snakemake.output.deck).parent
# a shared settled bed (calibration chutes of one composition), or None: the run settles itself
bed = snakemake.params.bed
info = write_deck(plan_deck(sc, int(snakemake.wildcards.seed)), workdir, bed=bed)
print(f"{workdir}: {info.n_flowing} flowing spheres {info.counts}, dt = {info.dt:.6g} "
      f"(shortest collision time {info.collision_time:.6g}), {info.end_step} steps after the tilt"
      f"{f', starting from the settled bed {bed}' if bed else ''}", file=sys.stderr)
