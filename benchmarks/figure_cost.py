"""CPU cost of a scene file's model figures (the continuum target's per-scene figures).

Solves every case of a scene file (not timed), then draws and saves each of the three figures
of ``workflow/scripts/model_scene_file.py`` (``analysis.figures.cases_figure``: ycom,
profiles, vavg) as PNG, ``--repeats`` times each, and prints the CPU time of each figure (the
minimum), its number of axes and the CPU per axes. ``--dpi`` and ``--fixed-legend`` (the
legends that do not ask for a place, those of the y_com panels, at the upper left instead of
matplotlib's "best" search; the profiles' legends ask for "best" and keep it) are the two
cheapening options tried for issue #16.

    python3 benchmarks/figure_cost.py [config/scenes/reduced-quat.yaml] [--dpi 200] [--fixed-legend]

The result is written to ``benchmarks/results/<date>-figure_cost.json`` (``benchmarks/record.py``;
``--no-record``: not).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import record

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis import figures as fg  # noqa: E402
from continuum import run  # noqa: E402
from scene import read_scene_file  # noqa: E402


def panels_of(scene_file: Path, cells: int | None = None) -> list[dict]:
    """The cases of a scene file as ``cases_figure`` takes them (each solved once)."""
    overrides = {"model": {"numerics": {"cells": cells}}} if cells else None
    out = []
    for sc in read_scene_file(scene_file, overrides=overrides):
        result = run(sc)
        out.append(fg.case_panel(sc, result.timeseries(), result.profiles(sc.profile_times())))
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene", type=Path, nargs="?", default=ROOT / "config" / "scenes" / "reduced-quat.yaml")
    p.add_argument("--dpi", type=int, default=200, help="as analysis.figures.save's default")
    p.add_argument("--fixed-legend", action="store_true", help="legends at the upper left, no 'best' search")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--cells", type=int, default=None, help="override the cases' grid (a quick run)")
    record.add_arguments(p)
    args = p.parse_args(argv)
    if not args.scene.is_file():
        print(f"figure_cost: {args.scene}: no such scene file", file=sys.stderr)
        return 2
    with record.Recorder("figure_cost", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    import matplotlib

    if args.fixed_legend:
        matplotlib.rcParams["legend.loc"] = "upper left"
    cases = panels_of(args.scene, args.cells)
    total = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("ycom", "profiles", "vavg"):
            cpus = []
            for _ in range(max(1, args.repeats)):
                start = time.process_time()
                fig = fg.cases_figure(kind, cases)
                n_axes = len([ax for ax in fig.get_axes() if ax.get_visible()]) + \
                    sum(len(ax.child_axes) for ax in fig.get_axes() if ax.get_visible())
                fg.save(fig, Path(tmp) / kind, ["png"], dpi=args.dpi, crop=False)
                cpus.append(time.process_time() - start)
            total += min(cpus)
            print(f"{kind:>8}: CPU {min(cpus):.2f} s, {n_axes} axes, {1e3 * min(cpus) / n_axes:.0f} ms per axes")
            rec.figures[f"{kind}_cpu_s"] = round(min(cpus), 3)
            rec.figures[f"{kind}_axes"] = n_axes
    print(f"{args.scene.stem}: {len(cases)} cases, three figures {total:.2f} s of CPU (dpi {args.dpi}"
          f"{', fixed legends' if args.fixed_legend else ''})")
    rec.figures.update({"scene": args.scene.stem, "cases": len(cases), "dpi": args.dpi, "cells": args.cells,
                        "fixed_legend": args.fixed_legend, "total_cpu_s": round(total, 3)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
