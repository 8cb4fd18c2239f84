"""Work-precision study of one model case: grids x tolerances against a finer reference."""

import json
import sys
from pathlib import Path

from analysis import figures as fg
from analysis.accuracy.figures import work_precision_figure
from continuum.studies import work_precision
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

settings = snakemake.params.settings
sc = load_scene(snakemake.input.scene)
wp = work_precision(sc, cells=settings["cells"], rtols=settings["rtols"], reference_rtol=settings["reference_rtol"])
wp.table.insert(0, "case", snakemake.wildcards.case)
wp.table.to_csv(snakemake.output.table, index=False, float_format="%.6g")
facts = {**wp.to_dict(), "case": snakemake.wildcards.case, "parameters": sc.parameters.describe(),
         "t_end": sc.t_end, "surface_refinement": sc.model["numerics"]["surface_refinement"]}
Path(snakemake.output.facts).write_text(json.dumps(facts, indent=1))
fg.save(work_precision_figure(wp.table, wp.default, wp.order_space, title=snakemake.wildcards.case), snakemake.output.figure[:-4], snakemake.config["figure_formats"])
d = wp.table[wp.table["is_default"]]
print(f"{sc.name}: reference {wp.reference}; default {d.to_dict(orient='records')}; order {wp.order_space}, "
      f"in rtol {wp.order_rtol}", file=sys.stderr)
