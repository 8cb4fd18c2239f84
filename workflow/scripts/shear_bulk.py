"""Bin one shear case over its steady window (as a calibration chute) and read its wall record."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")

from analysis import calibration as cal  # noqa: E402
from analysis.shear import analyse_shear_run  # noqa: E402
from scene import load_scene  # noqa: E402

sc = load_scene(snakemake.input.scene)
settings = cal.Settings.from_config(snakemake.params.settings)
run_dirs = [Path(p).parent for p in snakemake.input.runs]
summary, profiles, series = analyse_shear_run(run_dirs, sc.species_names, sc.diameters, sc.t_end, settings)
summary.update(case=sc.name, scene=sc.name, seeds=[int(s) for s in sc.dem["seeds"]], species=sc.species_names,
               diameters=sc.diameters)
cal.write_bulk(Path(snakemake.output.bulk).parent, summary, profiles, series)
print(f"{sc.name}: {summary['state']}, I = {summary.get('I')}, mu = {summary.get('mu')}, wall {summary['wall']}",
      file=sys.stderr)
