"""Wall time of `snakemake continuum` from scratch, optionally alternating with another commit.

Issue #16 asks for the continuum target (every model scene at the paper's size, its figures and
overlays, the alpha_M map) in under 25 s from scratch on 2 cores. Each run works in a git
worktree of the commit (results, logs and .snakemake removed first), with that worktree's
packages first on PYTHONPATH (so its jobs import its own code, not an installed one), and
prints the wall time, the load average and the model jobs' CPU split from their logs
(imports, cases, figures). With ``--against REF`` the runs alternate between HEAD and REF,
so that a machine whose speed drifts affects both alike; the medians are printed last.

The time a `snakemake` start spends importing the SLURM executor plugin is printed once:
the plugin runs `scontrol show config` as it is imported, which waits for the SLURM daemons
where a slurm.conf names a controller that is not running (about MessageTimeout - 1 s;
scripts/slurm_stop.sh puts the test cluster's own slurm.conf aside once its daemons are gone).

    python3 benchmarks/continuum_target.py [--repeats 3] [--against REF] [--cores 2] [--no-record]

The result (every run's wall time and CPU split, the medians) is written to
``benchmarks/results/<date>-continuum_target.json`` (``benchmarks/record.py``).
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import record
from record import load_average
from worktrees import environment, remove, worktree

SPLIT = re.compile(r"CPU: imports ([\d.]+) s, cases ([\d.]+) s, figures ([\d.]+) s")


def cpu_split(tree: Path) -> tuple[float, float, float]:
    """Sum over the model jobs' logs of their imports, cases and figures CPU (s)."""
    totals = [0.0, 0.0, 0.0]
    for log in (tree / "logs" / "figures").glob("*/model.log"):
        match = SPLIT.search(log.read_text())
        if match:
            totals = [a + float(b) for a, b in zip(totals, match.groups())]
    return tuple(totals)


def one_run(tree: Path, cores: int) -> dict:
    for name in ("results", "logs", ".snakemake"):
        shutil.rmtree(tree / name, ignore_errors=True)
    load = load_average()
    start = time.perf_counter()
    done = subprocess.run(["snakemake", "continuum", "--cores", str(cores)], cwd=tree, env=environment(tree),
                          capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"snakemake continuum failed in {tree} (exit {done.returncode}):\n{done.stderr[-2000:]}")
    return {"wall": wall, "load": load, "split": cpu_split(tree)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=3, help="runs per commit (alternating with --against)")
    p.add_argument("--against", default=None, help="another commit to alternate with (e.g. the one before a change)")
    p.add_argument("--cores", type=int, default=2)
    record.add_arguments(p)
    args = p.parse_args(argv)
    with record.Recorder("continuum_target", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import snakemake_executor_plugin_slurm"], capture_output=True)
    plugin = time.perf_counter() - start
    print(f"importing the SLURM executor plugin: {plugin:.1f} s "
          f"(part of every snakemake start)")
    rec.figures["slurm_plugin_import_s"] = round(plugin, 2)
    refs = ["HEAD"] + ([args.against] if args.against else [])
    runs = []
    with tempfile.TemporaryDirectory(prefix="continuum-target-") as tmp:
        trees = {ref: worktree(ref, Path(tmp)) for ref in refs}
        walls = {ref: [] for ref in refs}
        try:
            for k in range(args.repeats):
                for ref in refs:
                    r = one_run(trees[ref], args.cores)
                    walls[ref].append(r["wall"])
                    imports, cases, figures = r["split"]
                    runs.append({"ref": ref, "commit": trees[ref].name, "run": k + 1, "wall_s": round(r["wall"], 2),
                                 "cpu_imports_s": imports, "cpu_cases_s": cases, "cpu_figures_s": figures,
                                 "load_before": r["load"]})
                    print(f"{ref:>12s} ({trees[ref].name}) run {k + 1}: {r['wall']:.1f} s wall; model jobs' CPU: "
                          f"imports {imports:.1f} s, cases {cases:.1f} s, figures {figures:.1f} s; "
                          f"load before {r['load']}", flush=True)
        finally:
            remove(trees.values())
    rec.figures["runs"] = runs
    rec.figures["median_wall_s"] = {}
    for ref in refs:
        median = statistics.median(walls[ref])
        rec.figures["median_wall_s"][f"{ref} ({trees[ref].name})"] = round(median, 2)
        print(f"median {ref} ({trees[ref].name}): {median:.1f} s wall over "
              f"{len(walls[ref])} runs (target: under 25 s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
