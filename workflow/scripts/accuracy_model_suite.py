"""Run every case of the stiff/extreme model suite at its own grid and t_end; one row per case."""

import json
import sys
from pathlib import Path

import pandas as pd

from continuum.studies import run_case
from scene import read_scene_file

sys.stderr = open(snakemake.log[0], "w")

rows = []
for sc in read_scene_file(snakemake.input.suite):
    out = run_case(sc)
    out["description"] = sc.data["description"]
    rows.append(out)
    print(f"{out['case']}: {out['outcome']} in {out['wall_time_s']:.2f} s {out['message']}", file=sys.stderr)
Path(snakemake.output.facts).write_text(json.dumps(rows, indent=1))
flat = []
for r in rows:
    row = {k: r.get(k) for k in ("case", "outcome", "cells", "steps", "rhs_evaluations", "wall_time_s",
                                 "sum_f_error", "inventory_error", "t_reached")}
    for name, lo, hi in zip(r["species"], r.get("f_min", []), r.get("f_max", [])):
        row[f"f_min_{name}"], row[f"f_max_{name}"] = lo, hi
    row["message"] = r["message"]
    flat.append(row)
table = pd.DataFrame(flat)
table = table[[c for c in table.columns if c != "message"] + ["message"]]     # species bounds before the message
table.to_csv(snakemake.output.table, index=False, float_format="%.6g")
