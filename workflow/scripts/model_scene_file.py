"""The model-only cases of one scene file: resolved scenes, runs, panel figures, overlays."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path  # noqa: E402

import pandas as pd  # noqa: E402

from analysis import figures as fg  # noqa: E402
from analysis.compare import formulation_differences  # noqa: E402
from continuum import run, write_outputs  # noqa: E402
from scene import load_case, write_scene  # noqa: E402

out = snakemake.output
formats = snakemake.config["figure_formats"]
panels = {}
for k, name in enumerate(snakemake.params.cases):
    sc = load_case(snakemake.input.scene_file, name)
    write_scene(sc, out.scenes[k])
    result = run(sc)
    write_outputs(result, sc, Path(out.runs[k]).parent)
    s = result.stats
    print(f"{name}: {s['cells']} cells, {s['wall_time_s']:.2f} s, sum f error {s['sum_f_error']:.1e}", file=sys.stderr)
    panels[name] = {"name": name, "species": sc.species_names, "diameters": sc.diameters,
                    "timeseries": pd.read_csv(out.timeseries[k]), "profiles": pd.read_csv(out.profiles[k])}

cases = list(panels.values())
fg.save(fg.cases_figure("ycom", cases), out.ycom[:-4], formats)
fg.save(fg.cases_figure("profiles", cases), out.profiles_figure[:-4], formats)
fg.save(fg.cases_figure("vavg", cases), out.vavg[:-4], formats)

if snakemake.params.overlays:
    pairs, tables = [], []
    for pair, (a, b) in sorted(snakemake.params.overlays.items()):
        first, second = panels[a], panels[b]
        # species present in both (a reduced quaternary splits one species in two: compare the rest)
        common = [n for n in first["species"] if n in second["species"]]
        diameters = [first["diameters"][first["species"].index(n)] for n in common]
        table = formulation_differences(first["timeseries"], second["timeseries"], common)
        tables.append(table.assign(pair=pair, first=a, second=b))
        pairs.append({"label": pair, "names": (a, b), "species": common, "diameters": diameters, "first": first["timeseries"],
                      "second": second["timeseries"], "worst": float(table["max_abs_diff_y_com"].max())})
    pd.concat(tables)[["pair", "first", "second", "species", "max_abs_diff_y_com"]].to_csv(out.overlay_table[0], index=False)
    fg.save(fg.overlays_figure(pairs), out.overlays[0][:-4], formats)
