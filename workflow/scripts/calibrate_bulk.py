"""Bin the per-atom DEM stress of one calibration case over its steady window; judge steadiness."""

import sys
from pathlib import Path

from analysis.calibration.bulk import analyse_calibration_run, write_bulk
from analysis.calibration.settings import Settings
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

sc = load_scene(snakemake.input.scene)
cfg = snakemake.params.settings
settings = Settings.from_config(cfg)
run_dirs = [Path(p).parent for p in snakemake.input.runs]
summary, profiles, series = analyse_calibration_run(run_dirs, sc.theta_deg, sc.species_names, sc.diameters,
                                                        sc.t_end, settings)
summary.update(case=snakemake.wildcards.case, seeds=[int(s) for s in sc.dem["seeds"]], scene=sc.name,
               variant=sc.variant, species=sc.species_names, diameters=sc.diameters)
write_bulk(Path(snakemake.output.bulk).parent, summary, profiles, series)
print(f"{sc.name}: theta {sc.theta_deg:g}: {summary['state']} (v_avg change {summary['v_avg_change']})",
      file=sys.stderr)
