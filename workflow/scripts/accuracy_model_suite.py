"""Run every case of the stiff/extreme model suite at its own grid and t_end; one row per case
(continuum.studies.run_suite)."""

import json
import sys
from pathlib import Path

from continuum.studies import run_suite
from scene import read_scene_file

sys.stderr = open(snakemake.log[0], "w")

rows, table = run_suite(read_scene_file(snakemake.input.suite))
Path(snakemake.output.facts).write_text(json.dumps(rows, indent=1))
table.to_csv(snakemake.output.table, index=False, float_format="%.6g")
