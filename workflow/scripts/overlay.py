"""Two model formulations of one case overlaid (lines: first, symbols: second) and their difference."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from analysis import figures as fg  # noqa: E402
from scene import load_scene  # noqa: E402

first, second = (pd.read_csv(p) for p in snakemake.input[:2])
sc_first, sc_second = (load_scene(p) for p in snakemake.input.scenes)
cases = snakemake.params.cases
# species present in both (a reduced quaternary splits one species in two: compare the rest)
common = [n for n in sc_first.species_names if n in sc_second.species_names]
diam = [sc_first.diameters[sc_first.species_names.index(n)] for n in common]
rows = []
for n in common:
    diff = np.abs(np.interp(first["t"], second["t"], second[f"y_com_{n}"]) - first[f"y_com_{n}"])
    rows.append({"species": n, "max_abs_diff_y_com": float(diff.max())})
table = pd.DataFrame(rows)
table.to_csv(snakemake.output.table, index=False)
worst = table["max_abs_diff_y_com"].max()
fig = fg.ycom_figure(common, diam, dem=second, model=first, symbol_label=cases[1].rpartition("-")[2],
                     line_label=cases[0].rpartition("-")[2], title=f"{cases[0]} vs {cases[1]}: max |dy_com| = {worst:.2e}")
fg.save(fig, snakemake.output.figure[:-4], snakemake.config["figure_formats"])
