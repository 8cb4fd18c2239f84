"""One row per stiff/extreme DEM suite case: outcome, time step, steps, wall time, conservation, f bounds."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis.accuracy.study import dem_suite_row
from lammps_inputs import measure_restitution
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

rows = []
for case, run, tables, scene_file in zip(snakemake.params.cases, snakemake.input.runs, snakemake.input.tables,
                                         snakemake.input.scenes):
    sc = load_scene(scene_file)
    row = dem_suite_row(case, run, Path(tables).parent, expected=sc.dem["contact"])
    # the restitution the contacts really give: head-on collisions of every type pair in LAMMPS
    e = measure_restitution(sc, Path(snakemake.output.facts).parent / "collisions" / case, lmp=snakemake.params.lmp)
    row["e_measured_min"], row["e_measured_max"] = min(e.values()), max(e.values())
    row["description"] = sc.data["description"]
    rows.append(row)
    print(json.dumps(row), file=sys.stderr)
Path(snakemake.output.facts).write_text(json.dumps(rows, indent=1))
pd.DataFrame(rows).to_csv(snakemake.output.table, index=False, float_format="%.6g")
