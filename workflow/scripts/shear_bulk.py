"""One shear case over its steady window: binned as a calibration chute with its wall record, or
(Lees-Edwards) its global stress record."""

import sys
from pathlib import Path

from analysis.calibration.bulk import write_bulk
from analysis.calibration.settings import Settings
from analysis.calibration.shear import analyse_shear_run
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

sc = load_scene(snakemake.input.scene)
settings = Settings.from_config(snakemake.params.settings)
run_dirs = [Path(p).parent for p in snakemake.input.runs]
summary, profiles, series = analyse_shear_run(run_dirs, sc.species_names, sc.diameters, sc.t_end, settings)
summary.update(case=sc.name, scene=sc.name, seeds=[int(s) for s in sc.dem["seeds"]], species=sc.species_names,
               diameters=sc.diameters)
write_bulk(Path(snakemake.output.bulk).parent, summary, profiles, series)
print(f"{sc.name}: {summary['state']}, point {summary.get('point')}, "
      f"{'wall ' + str(summary['wall']) if 'wall' in summary else 'sigma_yy/P - 1 = ' + str(summary.get('sigma_yy_rel'))}",
      file=sys.stderr)
