"""All verdicts in one table (results/verdicts.csv) and one page (results/verdicts.html)."""

import sys

import pandas as pd

from analysis.verdicts.report import verdict_html

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
table = pd.concat([pd.read_csv(p) for p in inp.tables], ignore_index=True)
table.to_csv(out.table, index=False, float_format="%.6g")
figures = {case: [fig] for case, fig in zip(snakemake.params.cases, inp.figures)}
open(out.page, "w").write(verdict_html(table, figures, threshold=snakemake.params.threshold))
print(table.groupby("verdict").size().to_string(), file=sys.stderr)
