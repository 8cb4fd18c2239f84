"""Keep the DEM scale studies of a run as records, for the verdicts of later runs.

    python scripts/record_scale_study.py [RESULTS] [--out config/setup_effects/dem_scale]
                                         [--cases CASE ...] --command "THE RUN'S COMMAND"

After a run with the scale study (``snakemake --configfile config/config.yaml config/verify.yaml``),
each reference's table ``RESULTS/accuracy/dem_scale/<case>/small_scale.csv`` becomes a record
``<out>/<case>/`` with the set-up digest of the scene it was measured on (from the run's own
``RESULTS/<case>/scene.yaml``), the date, the commit, the command and the study's DEM cost
(CPU minutes of its runs, from ``RESULTS/benchmarks``). The default run's verdicts then carry
these effects as their set-up rows while the case's set-up stays the same
(``verdicts.recorded_scale_studies``, analysis.verdicts.recorded).

Bad input (no study, a damaged table, an output folder that is not a previous record) exits
with code 2 and one line, before anything is written.
"""

from __future__ import annotations

import argparse
import datetime
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks")]

from analysis.verdicts.recorded import STUDY_TABLE, check_record, write_record  # noqa: E402
from run_cost import read_costs  # noqa: E402  (the one reader of Snakemake's benchmark files)
from scene import SceneError, YamlError, read_yaml, setup_digest_of  # noqa: E402
from scene.cli import guarded  # noqa: E402


def study_cpu_minutes(costs, case: str) -> float:
    """CPU minutes of the study's own jobs: those of its derived cases ``<case>-*`` (the
    reference's runs are the scene's own and are not counted); ``costs``: :func:`run_cost.read_costs`."""
    return float(costs.loc[costs["job"].str.startswith(f"{case}-"), "cpu_s"].sum()) / 60.0


def commit_of(folder: Path) -> str:
    """The commit the results were made at: that of the repository holding them, '-' if none."""
    proc = subprocess.run(["git", "-C", str(folder), "rev-parse", "HEAD"], capture_output=True, text=True)
    return proc.stdout.strip() if proc.returncode == 0 else "-"


def record_studies(args) -> int:
    studies = args.results / "accuracy" / "dem_scale"
    cases = args.cases or sorted(table.parent.name for table in studies.glob(f"*/{STUDY_TABLE}"))
    if not cases:
        raise SceneError(str(studies), "file", f"no scale study here (no */{STUDY_TABLE})")
    planned = []
    for case in cases:       # everything checked before the first record is written
        table, scene_file = studies / case / STUDY_TABLE, args.results / case / "scene.yaml"
        for path in (table, scene_file):
            if not path.is_file():
                raise SceneError(str(path), "file", f"missing (did the scale study of {case} run?)")
        try:
            digest = setup_digest_of(read_yaml(scene_file))
        except YamlError as exc:
            raise SceneError(str(scene_file), "file", str(exc)) from None
        except (KeyError, TypeError, AttributeError) as exc:
            raise SceneError(str(scene_file), str(exc), "not a resolved DEM scene (no such field)") from None
        check_record(table, case, args.out)
        planned.append((case, table, digest))
    costs = read_costs(args.results / "benchmarks")
    commit = commit_of(args.results.resolve())
    for case, table, digest in planned:
        cpu = study_cpu_minutes(costs, case)
        folder = write_record(table, case, digest, args.out, measured=args.measured, commit=commit,
                              command=args.command, cpu_minutes=cpu)
        print(f"{folder}: {case}, set-up {digest}, {cpu:.1f} CPU min of DEM")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", nargs="?", default="results", type=Path, help="the run's results folder")
    parser.add_argument("--out", default=ROOT / "config/setup_effects/dem_scale", type=Path,
                        help="the records' folder (verdicts.recorded_scale_studies)")
    parser.add_argument("--cases", nargs="+", help="the references to record (default: every study of the run)")
    parser.add_argument("--command", required=True, help="the command that ran the study (kept in the record)")
    parser.add_argument("--measured", default=datetime.date.today().isoformat(), help="the date it ran")
    args = parser.parse_args(argv)
    return guarded(lambda: record_studies(args))


if __name__ == "__main__":
    raise SystemExit(main())
