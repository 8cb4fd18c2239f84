"""Mixtures in the shear cell against the monodisperse mu(I), phi(I) of the joint fit."""

import json
import sys
from pathlib import Path

from analysis.calibration.bulk import plain_json, read_bulk
from analysis.calibration.figures import mixture_figure
from analysis.figures import save
from analysis.calibration.shear import mixture_deviation

sys.stderr = open(snakemake.log[0], "w")

fit = json.loads(Path(snakemake.input.fit).read_text())
cases = [read_bulk(Path(p).parent) for p in snakemake.input.mixtures]
table, summary = mixture_deviation(cases, fit["mu_of_I"], fit["phi_of_I"])
table.to_csv(snakemake.output.table, index=False)
summary["fit"] = {k: fit[k]["values"] for k in ("mu_of_I", "phi_of_I")}
Path(snakemake.output.summary).write_text(json.dumps(plain_json(summary), indent=1))
save(mixture_figure(table, fit["mu_of_I"], fit["phi_of_I"]), snakemake.output.figure[:-4],
     snakemake.config["figure_formats"])
print(json.dumps(plain_json(summary), indent=1), file=sys.stderr)
