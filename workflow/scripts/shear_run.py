"""Write the deck of one shear seed and run it; complete.json = dem.json of the finished run."""

import json
import shutil
import sys
from pathlib import Path

from lammps_inputs import LammpsError
from lammps_inputs.shear_deck import build_shear_deck, run_shear_deck
from scene import load_scene

log = open(snakemake.log[0], "w", buffering=1)
sys.stderr = log

sc = load_scene(snakemake.input.scene)
workdir = Path(snakemake.output.complete).parent
if workdir.exists():
    shutil.rmtree(workdir)
build_shear_deck(sc, int(snakemake.wildcards.seed), workdir, lmp=snakemake.params.lmp)
try:
    result = run_shear_deck(workdir, lmp=snakemake.params.lmp, out=log)
except LammpsError as exc:
    print(f"error: {exc}", file=log)
    sys.exit(3)
meta = json.loads((workdir / "dem.json").read_text())
meta["wall_time_s_all_attempts"] = result.wall_seconds
Path(snakemake.output.complete).write_text(json.dumps(meta, indent=2) + "\n")
print(f"{sc.name}: {meta['n_atoms']} atoms, {result.wall_seconds:.1f} s", file=log)
