"""Both models (one phi_max as in the paper; composition-dependent phi_max(f)) against one DEM case."""

import sys
from pathlib import Path

import pandas as pd

from analysis.calibration import figures as cf
from analysis.compare import compare, gap_change
from analysis.figures import save
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
out_dir = Path(out.table).parent
dem_dir = Path(inp.dem_timeseries).parent
rows = []
for label, model_dir in (("phi_max (paper)", Path(inp.model_timeseries).parent),
                         ("phi_max(f)", Path(inp.comp_timeseries).parent)):
    summary = compare(model_dir, dem_dir, out_dir / model_dir.name, name=snakemake.wildcards.case)
    rows.append({"model": label, **{k: v for k, v in summary.items() if k != "scene"}})
table = pd.DataFrame(rows)
table.insert(1, "chi_phi", sc.params["chi_phi"])
table.to_csv(out.table, index=False)
# does phi_max(f) narrow the model-DEM gap? each error of the paper's model against the option's
gap_change(rows[0], rows[1]).to_csv(out.gap, index=False)
tables = {label: (pd.read_csv(Path(d) / "timeseries.csv"), pd.read_csv(Path(d) / "profiles.csv"))
          for label, d in (("model, phi_max (paper)", Path(inp.model_timeseries).parent),
                           ("model, phi_max(f)", Path(inp.comp_timeseries).parent))}
dem = (pd.read_csv(inp.dem_timeseries), pd.read_csv(inp.dem_profiles))
save(cf.phi_composition_figure(sc.species_names, sc.diameters, dem, tables, sc.t_end), out.figure[:-4], snakemake.config["figure_formats"])
print(table.to_string(), file=sys.stderr)
