"""What each part of a workflow run cost, from the jobs' own benchmark files.

    python benchmarks/run_cost.py [results/benchmarks] [--wall SECONDS]

Every rule writes ``results/benchmarks/...tsv`` (Snakemake's ``benchmark:``: the job's wall
time ``s`` and CPU time). This sums them by part of the run (DEM scene runs, calibration
chutes, shear cells, the DEM accuracy studies, model jobs, analysis) and prints jobs,
job-seconds (wall time summed over jobs: core-seconds for the one-core jobs) and CPU seconds per
part, and the largest job of each. ``--wall`` (the run's measured wall time) adds how full the
cores were. A job's wall time includes any time it waited for a core it shared. The table is
written to ``benchmarks/results/<date>-run_cost.json`` (``benchmarks/record.py``; ``--no-record``: not).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import record

#: DEM cases that belong to an accuracy study rather than to a scene's comparison
STUDY_MARKERS = ("-box", "-depth", "-base")


def part_of(relative: Path) -> str:
    """The part of the run a benchmark file (path below results/benchmarks) belongs to."""
    top, name = relative.parts[0], relative.name
    if top == "shear":
        return "calibration: shear cells" if name.startswith("run_") else "calibration: fits and set-up"
    if top == "beds":
        return "DEM: settled beds"
    if top == "calibration":
        return "calibration: fits and set-up"
    if top in ("figures",) or name.startswith(("work_precision", "continuum", "alpha_map")):
        return "model: scenes, figures, work-precision"
    if top == "accuracy":
        return "accuracy: DEM studies" if name.startswith(("dem", "base_roughness")) else "analysis and comparison"
    if name.startswith(("dem_run", "dem_deck")):
        case = top
        if case.startswith("calib-"):
            return "calibration: chutes"
        if case.startswith("dem-stiff"):
            return "accuracy: DEM studies"
        if any(marker in case for marker in STUDY_MARKERS):
            return "accuracy: DEM studies"
        return "DEM: scene runs"
    if name.startswith(("calibration_bulk", "refit_scene")):
        return "calibration: fits and set-up"
    return "analysis and comparison"


def read_costs(root: Path):
    """One row per benchmark file: part, path, wall s, CPU s (refused with exit 2 if unreadable)."""
    import pandas as pd

    if not root.is_dir():
        print(f"error: {root}: folder: not found (a workflow run writes it)", file=sys.stderr)
        raise SystemExit(2)
    rows = []
    for path in sorted(root.rglob("*.tsv")):
        try:
            table = pd.read_csv(path, sep="\t")
            wall, cpu = float(table["s"].iloc[-1]), float(table["cpu_time"].iloc[-1])
        except (KeyError, IndexError, ValueError, pd.errors.ParserError, pd.errors.EmptyDataError):
            print(f"error: {path}: s, cpu_time: not a Snakemake benchmark file", file=sys.stderr)
            raise SystemExit(2)
        rows.append({"part": part_of(path.relative_to(root)), "job": str(path.relative_to(root)), "wall_s": wall,
                     "cpu_s": cpu})
    if not rows:
        print(f"error: {root}: files: no benchmark files", file=sys.stderr)
        raise SystemExit(2)
    return pd.DataFrame(rows)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("root", nargs="?", default="results/benchmarks", type=Path)
    p.add_argument("--wall", type=float, default=None, help="the run's wall time in s")
    p.add_argument("--cores", type=int, default=2)
    record.add_arguments(p)
    args = p.parse_args(argv)
    costs = read_costs(args.root)
    with record.Recorder("run_cost", args) as rec:
        return table(args, costs, rec)


def table(args, costs, rec) -> int:
    rec.figures["parts"] = []
    print("| part | jobs | job-minutes | CPU minutes | largest job (min) |")
    print("|---|---|---|---|---|")
    for part, group in sorted(costs.groupby("part"), key=lambda kv: -kv[1]["wall_s"].sum()):
        top = group.loc[group["wall_s"].idxmax()]
        print(f"| {part} | {len(group)} | {group['wall_s'].sum() / 60:.1f} | {group['cpu_s'].sum() / 60:.1f} | "
              f"{top['job']} ({top['wall_s'] / 60:.1f}) |")
        rec.figures["parts"].append({"part": part, "jobs": len(group), "job_minutes": round(group["wall_s"].sum() / 60, 1),
                                     "cpu_minutes": round(group["cpu_s"].sum() / 60, 1), "largest_job": top["job"],
                                     "largest_job_minutes": round(top["wall_s"] / 60, 1)})
    total = costs["wall_s"].sum()
    print(f"| all | {len(costs)} | {total / 60:.1f} | {costs['cpu_s'].sum() / 60:.1f} | |")
    rec.figures.update({"jobs": len(costs), "job_minutes": round(total / 60, 1),
                        "cpu_minutes": round(costs["cpu_s"].sum() / 60, 1), "run_wall_s": args.wall,
                        "cores": args.cores})
    if args.wall:
        print(f"\nrun wall time {args.wall / 60:.1f} min on {args.cores} cores: the jobs' time fills "
              f"{100 * total / (args.cores * args.wall):.0f} % of the cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
