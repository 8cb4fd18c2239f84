"""One DEM scene on its own and on rougher bases: slip at the base and the comparison (analysis.accuracy.study)."""

import sys
from pathlib import Path

from analysis import figures as fg
from analysis.accuracy.study import base_roughness_effects_of, base_roughness_term_of
from analysis.accuracy.figures import base_roughness_figure
from analysis.compare import read_tables
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out, par = snakemake.input, snakemake.output, snakemake.params
own = load_scene(inp.ref_scene).dem["base_roughness"]
label = f"own base (d = {float(own['d']):g} d_s, {float(own['layers']):g} layer(s))"
runs = {label: (Path(inp.ref_dem).parent, Path(inp.ref_model).parent)}
bases = {label: own}
for lab, base, dem, model in zip(par.labels, par.bases, inp.dem, inp.models):
    runs[lab] = (Path(dem).parent, Path(model).parent)
    bases[lab] = base
tables = {lab: (read_tables(d), read_tables(m)) for lab, (d, m) in runs.items()}
table = base_roughness_effects_of(tables, bases)
table.to_csv(out.table, index=False, float_format="%.6g")
term = base_roughness_term_of(tables, table)
term.to_csv(out.term, index=False, float_format="%.6g")
fg.save(base_roughness_figure(tables, float(table["t_compared"].iloc[0])), out.figure[:-4],
        snakemake.config["figure_formats"])
print(table.to_string(), term.to_string(), sep="\n", file=sys.stderr)
