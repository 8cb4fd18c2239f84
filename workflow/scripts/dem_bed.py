"""Settle one shared bed (rule dem_bed): write its settle-only deck and run it on one rank."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import json  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

log = open(snakemake.log[0], "w", buffering=1)
sys.stderr = log

from lammps_inputs import LammpsError  # noqa: E402
from lammps_inputs.deck import plan_deck, write_bed  # noqa: E402
from lammps_inputs.run import run_bed  # noqa: E402
from scene import load_scene  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

beddir = Path(snakemake.output.settled).parent
write_bed(plan_deck(load_scene(snakemake.input.scene), int(snakemake.wildcards.seed)), beddir)
try:
    meta = run_bed(beddir, lmp=snakemake.params.lmp, out=log)
except LammpsError as exc:
    print(f"LAMMPS failed: {exc}", file=log)
    raise SystemExit(1)
Path(snakemake.output.settled).write_text(json.dumps(meta, indent=1))
