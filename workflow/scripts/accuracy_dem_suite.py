"""One row per stiff/extreme DEM suite case: outcome, time step, steps, wall time, conservation, f bounds."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import json  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402

from analysis.accuracy import dem_suite_row  # noqa: E402
from lammps_inputs import measure_restitution  # noqa: E402
from scene import load_scene  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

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
