"""All verdicts in one table (results/verdicts.csv) and one page (results/verdicts.html)."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402

from analysis.verdict_report import verdict_html  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

inp, out = snakemake.input, snakemake.output
table = pd.concat([pd.read_csv(p) for p in inp.tables], ignore_index=True)
table.to_csv(out.table, index=False, float_format="%.6g")
figures = {case: [fig] for case, fig in zip(snakemake.params.cases, inp.figures)}
open(out.page, "w").write(verdict_html(table, figures, threshold=snakemake.params.threshold))
print(table.groupby("verdict").size().to_string(), file=sys.stderr)
