"""Settle one shared bed (rule dem_bed): write its settle-only deck and run it on one rank."""

import json
import sys
from pathlib import Path

from lammps_inputs import LammpsError
from lammps_inputs.deck import plan_deck, write_bed
from lammps_inputs.run import run_bed
from scene import load_scene

log = open(snakemake.log[0], "w", buffering=1)
sys.stderr = log

beddir = Path(snakemake.output.settled).parent
write_bed(plan_deck(load_scene(snakemake.input.scene), int(snakemake.wildcards.seed)), beddir)
try:
    meta = run_bed(beddir, lmp=snakemake.params.lmp, out=log)
except LammpsError as exc:
    print(f"LAMMPS failed: {exc}", file=log)
    raise SystemExit(1)
Path(snakemake.output.settled).write_text(json.dumps(meta, indent=1))
