"""The base study: every core scene on its own base and on other bases (analysis.accuracy.study.base_study)."""

import sys
from pathlib import Path

from analysis import figures as fg
from analysis.accuracy.figures import base_study_figure
from analysis.accuracy.study import base_study
from analysis.compare import read_tables
from analysis.verdicts.seeds import read_seed_tables
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, par = snakemake.input, snakemake.params
tables, bases, costs, seeds = {}, {}, {}, {}
for reference, label, scene_file, dem, model in zip(par.references, par.labels, inp.scenes, inp.dem, inp.models):
    base = load_scene(scene_file).dem["base_roughness"]
    dem_dir = Path(dem).parent
    tables.setdefault(reference, {})[label] = (read_tables(dem_dir), read_tables(Path(model).parent))
    bases.setdefault(reference, {})[label] = base
    costs.setdefault(reference, {})[label] = sorted(dem_dir.glob("seed*/complete.json"))
    seed_ts, seed_prof = read_seed_tables(dem_dir)
    seeds.setdefault(reference, {})[label] = list(zip(seed_ts, seed_prof)) if seed_ts else []
table = base_study(tables, bases, costs, par.slip_limit, seeds)
table.to_csv(snakemake.output.table, index=False, float_format="%.6g")
fg.save(base_study_figure(table, par.slip_limit), snakemake.output.figure[:-4], snakemake.config["figure_formats"])
print(table.to_string(), file=sys.stderr)
