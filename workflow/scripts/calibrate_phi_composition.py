"""Both models (one phi_max as in the paper; composition-dependent phi_max(f)) against one DEM case."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402

from analysis import calibration_figures as cf  # noqa: E402
from analysis.compare import compare, gap_change  # noqa: E402
from analysis.figures import save  # noqa: E402
from scene import load_scene  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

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
