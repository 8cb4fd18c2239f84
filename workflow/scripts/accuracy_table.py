"""Gather per-case tables of the accuracy study into one CSV (work-precision or DEM suite rows)."""

import sys

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")

table = pd.concat([pd.read_csv(p) for p in snakemake.input], ignore_index=True)
table.to_csv(snakemake.output[0], index=False, float_format="%.6g")
print(f"{len(table)} rows from {len(snakemake.input)} tables", file=sys.stderr)
