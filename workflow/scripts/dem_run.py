"""Run (or resume) one DEM seed; LAMMPS's thermo output goes to the rule log as it runs."""

import json
import shutil
import sys
import time
from pathlib import Path

log = open(snakemake.log[0], "a", buffering=1)
sys.stderr = log

from lammps_inputs import LammpsError, read_meta, run_deck  # noqa: E402

workdir = Path(snakemake.input.deck).parent
start = time.time()
try:
    result = run_deck(workdir, ranks=snakemake.threads, lmp=snakemake.params.lmp, out=log)
except LammpsError as exc:
    print(f"LAMMPS failed: {exc}", file=log)
    raise SystemExit(1)
meta = read_meta(workdir)
meta["wall_time_s_this_attempt"] = time.time() - start
meta["ranks"] = snakemake.threads
Path(snakemake.output.complete).write_text(json.dumps(meta, indent=1))
