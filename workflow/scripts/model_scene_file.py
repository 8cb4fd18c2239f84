"""The model-only cases of one scene file: resolved scenes, runs, panel figures, overlays."""

import sys
import time

sys.stderr = open(snakemake.log[0], "w")
_clock = {"start": time.process_time()}

from pathlib import Path

from analysis import figures as fg
from analysis.compare import overlay_differences
from continuum import run, write_outputs
from scene import read_scene_file, write_scene

_clock["imported"] = time.process_time()
out = snakemake.output
formats = snakemake.config["figure_formats"]
panels = {}
# the file read and checked once (load_case per case re-read it: 0.11 s a case)
scenes = {sc.name: sc for sc in read_scene_file(snakemake.input.scene_file)}
for k, name in enumerate(snakemake.params.cases):
    sc = scenes[name]
    write_scene(sc, out.scenes[k])
    result = run(sc)
    # in memory, not re-read: the overlays compare beyond the CSV's 8 digits
    timeseries, profiles = result.timeseries(), result.profiles(sc.profile_times())
    write_outputs(result, sc, Path(out.runs[k]).parent, tables=(timeseries, profiles))
    s = result.stats
    print(f"{name}: {s['cells']} cells, {s['wall_time_s']:.2f} s, sum f error {s['sum_f_error']:.1e}", file=sys.stderr)
    panels[name] = fg.case_panel(sc, timeseries, profiles)

_clock["solved"] = time.process_time()
cases = list(panels.values())
# laid out by tight_layout: no crop (its extra draw was a third of this job's figure time)
fg.save(fg.cases_figure("ycom", cases), out.ycom[:-4], formats, crop=False)
fg.save(fg.cases_figure("profiles", cases), out.profiles_figure[:-4], formats, crop=False)
fg.save(fg.cases_figure("vavg", cases), out.vavg[:-4], formats, crop=False)

if snakemake.params.overlays:               # as the scene file declares them, in its order
    table, pairs = overlay_differences(snakemake.params.overlays, panels)
    table.to_csv(out.overlay_table[0], index=False)
    fg.save(fg.overlays_figure(pairs), out.overlays[0][:-4], formats, crop=False)

_clock["drawn"] = time.process_time()
print(f"CPU: imports {_clock['imported'] - _clock['start']:.2f} s, cases {_clock['solved'] - _clock['imported']:.2f} s, "
      f"figures {_clock['drawn'] - _clock['solved']:.2f} s", file=sys.stderr)
