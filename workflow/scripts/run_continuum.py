"""Run the continuum model of a case: at its own depth, matched to its DEM, or restarted from DEM.

A model-only case (rule model) also gets its paper-style figures here, in the same job.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd  # noqa: E402

from continuum import run, write_outputs  # noqa: E402
from scene import load_case, load_scene, write_scene  # noqa: E402

if "scene_file" in snakemake.input.keys():
    # a model-only case resolves its own scene (rule model)
    facts = snakemake.params.case
    sc = load_case(snakemake.input.scene_file, facts["name"])
    write_scene(sc, snakemake.output.scene)
else:
    sc = load_scene(snakemake.input.scene)
overrides = snakemake.params.get("model_overrides", None)
if overrides:
    sc = sc.with_changes(model={**sc.model, **overrides})
h_min = None
if "dem_timeseries" in snakemake.input.keys():
    # same material as the DEM layer: its flowing solid volume per base area over phi_max
    dem_ts = pd.read_csv(snakemake.input.dem_timeseries)
    h_min = float(dem_ts["solid_depth"].iloc[0]) / sc.params["phi_max"]
if "dem_profiles" in snakemake.input.keys():
    t0 = float(snakemake.params.restart_time)
    prof = pd.read_csv(snakemake.input.dem_profiles)
    times = prof["t"].unique()
    t_near = times[abs(times - t0).argmin()]
    state = prof[prof["t"] == t_near].copy()
    state["h"] = float(dem_ts["h"].iloc[(dem_ts["t"] - t_near).abs().argmin()])  # maps y to xi = y/h
    state.to_csv(snakemake.output.init, index=False)
    sc = sc.with_changes(init={"table": snakemake.output.init, "time": float(t_near)})
result = run(sc, h_min=h_min)
write_outputs(result, sc, snakemake.output.run.rsplit("/", 1)[0])
s = result.stats
print(f"{sc.name}: {s['cells']} cells, {s['wall_time_s']:.2f} s, sum f error {s['sum_f_error']:.1e}, "
      f"h_min {h_min if h_min is not None else sc.depth:.4g}", file=sys.stderr)

if "ycom" in snakemake.output.keys():
    from analysis import figures as fg  # noqa: E402

    formats = snakemake.config["figure_formats"]
    names, d = sc.species_names, sc.diameters
    ts, prof = pd.read_csv(snakemake.output.timeseries), pd.read_csv(snakemake.output.profiles)
    fg.save(fg.ycom_figure(names, d, model=ts, title=sc.name), snakemake.output.ycom[:-4], formats)
    fg.save(fg.profiles_figure(names, d, model=prof), snakemake.output.profiles_figure[:-4], formats)
    fg.save(fg.vavg_figure(model=ts), snakemake.output.vavg[:-4], formats)
