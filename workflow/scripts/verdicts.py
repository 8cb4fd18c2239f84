"""All verdicts in one table (results/verdicts.csv) and one page (results/verdicts.html), with
the mutation table (results/mutations.csv)."""

import sys

import pandas as pd

from analysis.verdicts.report import verdict_html

sys.stderr = open(snakemake.log[0], "w")

inp, out, params = snakemake.input, snakemake.output, snakemake.params
table = pd.concat([pd.read_csv(p) for p in inp.tables], ignore_index=True)
table.to_csv(out.table, index=False, float_format="%.6g")
figures = {case: [bands, kinematic] for case, bands, kinematic in zip(params.cases, inp.figures,
                                                                     inp.kinematic_figures)}
mutations = pd.read_csv(inp.mutations)
open(out.page, "w").write(verdict_html(table, figures, mutations=mutations, alpha=params.significance,
                                       power_=params.power))
print(table.groupby(["kind", "verdict"]).size().to_string(), file=sys.stderr)
