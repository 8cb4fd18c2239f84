"""Bin the per-atom DEM stress of one calibration case over its steady window; judge steadiness."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

from analysis import calibration as cal  # noqa: E402
from scene import load_scene  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

sc = load_scene(snakemake.input.scene)
cfg = snakemake.params.settings
settings = cal.Settings.from_config(cfg)
run_dirs = [Path(p).parent for p in snakemake.input.runs]
summary, profiles, series = cal.analyse_calibration_run(run_dirs, sc.theta_deg, sc.species_names, sc.diameters,
                                                        sc.t_end, settings)
summary.update(case=snakemake.wildcards.case, seeds=[int(s) for s in sc.dem["seeds"]], scene=sc.name,
               variant=sc.variant, species=sc.species_names, diameters=sc.diameters)
cal.write_bulk(Path(snakemake.output.bulk).parent, summary, profiles, series)
print(f"{sc.name}: theta {sc.theta_deg:g}: {summary['state']} (v_avg change {summary['v_avg_change']})",
      file=sys.stderr)
