"""Gather per-case tables of the accuracy study into one CSV (work-precision or DEM suite rows)."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

table = pd.concat([pd.read_csv(p) for p in snakemake.input], ignore_index=True)
table.to_csv(snakemake.output[0], index=False, float_format="%.6g")
print(f"{len(table)} rows from {len(snakemake.input)} tables", file=sys.stderr)
