"""Both models (one phi_max as in the paper; composition-dependent phi_max(f)) against one DEM case
(analysis.calibration.phi_composition)."""

import sys
from pathlib import Path

from analysis.calibration.phi_composition import compare_phi_composition
from analysis.figures import save
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
result = compare_phi_composition(load_scene(inp.scene), snakemake.wildcards.case, Path(inp.model_timeseries).parent,
                                 Path(inp.comp_timeseries).parent, Path(inp.dem_timeseries).parent,
                                 Path(out.table).parent)
result.table.to_csv(out.table, index=False)
result.gap.to_csv(out.gap, index=False)
save(result.figure, out.figure[:-4], snakemake.config["figure_formats"])
print(result.table.to_string(), file=sys.stderr)
