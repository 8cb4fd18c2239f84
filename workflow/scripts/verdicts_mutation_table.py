"""The mutation tables of every case in one (results/mutations.csv)."""

import sys

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")

tables = [pd.read_csv(p) for p in snakemake.input]
table = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame(
    columns=["case", "model", "perturbation", "observable", "verdict_before", "verdict_after", "flipped", "why"])
table.to_csv(snakemake.output[0], index=False, float_format="%.6g")
if len(table):
    print(table.groupby("perturbation")["flipped"].sum().to_string(), file=sys.stderr)
