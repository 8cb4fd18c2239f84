"""Does a change keep the workbench's behaviour? The continuum target's outputs and the DEM decks
of HEAD against another commit.

Runs ``snakemake continuum`` in a git worktree of each commit (its own packages first on
PYTHONPATH) and prints, per model case, the largest difference of the centres of mass
``y_com_*`` (in d_s) and of the concentrations ``f_*`` of the profiles; then writes the DEM deck
of every DEM case of every scene file (small variant, or the paper's where a scene has no
small one; seed 1) with each commit and compares the
LAMMPS inputs (``in.*``, ``data.init``) byte for byte. A restructuring must print
``decks: all identical`` and differences at the solver's tolerance.

    python3 benchmarks/same_behaviour.py --against REF [--cores 2] [--keep DIR]
"""

from __future__ import annotations

import argparse
import filecmp
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

import record
from worktrees import environment, remove, worktree


def model_outputs(tree: Path, cores: int) -> dict[str, tuple[pd.DataFrame, pd.DataFrame]]:
    """``snakemake continuum`` in ``tree``; each case's (timeseries, profiles)."""
    done = subprocess.run(["snakemake", "continuum", "--cores", str(cores)], cwd=tree, env=environment(tree),
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"snakemake continuum failed in {tree}:\n{done.stderr[-2000:]}")
    return {p.parent.parent.name: (pd.read_csv(p), pd.read_csv(p.with_name("profiles.csv")))
            for p in sorted((tree / "results").glob("*/model/timeseries.csv"))}


def largest_differences(a: dict, b: dict) -> pd.DataFrame:
    """Per case present in both: max |delta y_com| (d_s) and max |delta f| of the profiles."""
    rows = []
    for case in sorted(set(a) | set(b)):
        if case not in a or case not in b:
            rows.append({"case": case, "note": "only in " + ("HEAD" if case in a else "the other")})
            continue
        (ts_a, pr_a), (ts_b, pr_b) = a[case], b[case]
        ycom = [c for c in ts_a.columns if c.startswith("y_com_")]
        f = [c for c in pr_a.columns if c.startswith("f_")]
        same_shape = ts_a.shape == ts_b.shape and pr_a.shape == pr_b.shape
        rows.append({"case": case,
                     "max_dy_com": float(np.max(np.abs(ts_a[ycom].to_numpy() - ts_b[ycom].to_numpy())))
                     if same_shape else np.nan,
                     "max_df": float(np.max(np.abs(pr_a[f].to_numpy() - pr_b[f].to_numpy()))) if same_shape else np.nan,
                     "note": "" if same_shape else "tables of different shape"})
    return pd.DataFrame(rows)


def dem_cases(tree: Path) -> list[tuple[str, str | None]]:
    """(scene file, case or None) of every scene file with a ``dem`` section."""
    out = []
    for path in sorted((tree / "config" / "scenes").glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        if "dem" not in data:
            continue
        cases = list(data.get("cases") or {})
        out += [(path.name, c) for c in cases] if cases else [(path.name, None)]
    return out


def write_decks(tree: Path, where: Path) -> dict[str, Path]:
    decks = {}
    for scene_file, case in dem_cases(tree):
        name = case or scene_file.removesuffix(".yaml")
        out = where / name
        cmd = [sys.executable, "-m", "lammps_inputs", f"config/scenes/{scene_file}", "--seed", "1", "-o", str(out)]
        cmd += ["--case", case] if case else []
        done = subprocess.run(cmd, cwd=tree, env=environment(tree), capture_output=True, text=True)
        if done.returncode != 0 and "dem.small.skip" in done.stderr:       # no small variant: the paper's
            done = subprocess.run(cmd + ["--variant", "paper"], cwd=tree, env=environment(tree),
                                  capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"{tree.name}: {' '.join(cmd[2:])}: {done.stderr.strip()}")
        decks[name] = out
    return decks


def deck_differences(a: dict[str, Path], b: dict[str, Path]) -> list[str]:
    """Names of the cases whose LAMMPS inputs differ, with the files that do."""
    out = []
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b:
            out.append(f"{name}: only in one commit")
            continue
        files = sorted({p.name for d in (a[name], b[name]) for p in d.iterdir()
                        if p.name.startswith("in.") or p.name == "data.init"})
        differ = [f for f in files if not ((a[name] / f).exists() and (b[name] / f).exists()
                                           and filecmp.cmp(a[name] / f, b[name] / f, shallow=False))]
        if differ:
            out.append(f"{name}: {', '.join(differ)}")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--against", required=True, help="the commit to compare HEAD with (e.g. the one before a change)")
    p.add_argument("--cores", type=int, default=2)
    p.add_argument("--keep", type=Path, default=None, help="keep the worktrees under this folder")
    record.add_arguments(p)
    args = p.parse_args(argv)

    with record.Recorder("same_behaviour", args) as rec, tempfile.TemporaryDirectory(prefix="same-behaviour-") as tmp:
        where = args.keep or Path(tmp)
        trees = [worktree("HEAD", where), worktree(args.against, where)]
        try:
            models = [model_outputs(t, args.cores) for t in trees]
            table = largest_differences(*models)
            print(table.to_string(index=False, float_format=lambda x: f"{x:.2e}"))
            print(f"largest |delta y_com| over {len(table)} cases: {table['max_dy_com'].max():.2e} d_s; "
                  f"largest |delta f|: {table['max_df'].max():.2e}")
            rec.figures.update(against=args.against, cases=len(table),
                               max_dy_com=float(table["max_dy_com"].max()), max_df=float(table["max_df"].max()),
                               worst_case=str(table.loc[table["max_dy_com"].idxmax(), "case"]))
            decks = [write_decks(t, Path(tmp) / f"decks-{t.name}") for t in trees]
            differ = deck_differences(*decks)
            print("decks: all identical" if not differ else "decks that differ:\n  " + "\n  ".join(differ),
                  f"({len(decks[0])} DEM cases)")
            rec.figures.update(dem_cases=len(decks[0]), decks_that_differ=differ)
        finally:
            if args.keep is None:
                remove(trees)
    return 0


if __name__ == "__main__":
    sys.exit(main())
