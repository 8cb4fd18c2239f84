"""What a new parameter set changes in the model-vs-DEM comparison of finished DEM cases.

    python scripts/parameter_set_effect.py --before OLD.yaml --after NEW.yaml [--csv OUT] CASE_DIR ...

Each CASE_DIR is a case's results folder (``results/<case>``: its resolved ``scene.yaml`` and
``dem/seed<k>/`` runs). The seeds whose LAMMPS run finished (its end marker) are binned as the
workflow's ``dem_bin`` does (analysis.dem.tables: a damaged run is refused; an unfinished seed is left
out and named); the
model of the case (matched to the DEM layer's material, as ``model_matched``) runs once with
each set, and the errors are the comparison's own (analysis.compare.timeseries_errors): RMS
over the DEM's times of v_avg and h, relative to the DEM's RMS level, with the DEM's seed spread
on the same scale where there are several seeds, and y_com (d_s). It
prints one row per case and set; nothing is written unless ``--csv`` names a file.

Bad input (a missing folder, set or scene, no finished seed, a damaged run) exits with code 2 and one line.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path


def _refuse(where: str, field: str, reason: str) -> None:
    print(f"error: {where}: {field}: {reason}", file=sys.stderr)
    raise SystemExit(2)


def completed_seeds(case_dir: Path) -> tuple[list[Path], list[str]]:
    """Run folders whose LAMMPS run wrote its end marker, and the seeds left out."""
    from scene.dump import FINISHED_FILE

    runs = sorted((case_dir / "dem").glob("seed*"))
    done = [r for r in runs if (r / FINISHED_FILE).is_file()]
    return done, [r.name for r in runs if r not in done]


def case_errors(case_dir: Path, sets: dict[str, Path]) -> list[dict]:
    """Rows of errors for one case, one per parameter set (``main`` has checked that it has a
    finished seed)."""
    import pandas as pd

    from analysis.dem import tables as dem
    from analysis.compare import matched_h_min, model_at_dem_times, timeseries_errors
    from analysis.dem.spanwise import SpanwiseSpec
    from continuum import run
    from scene import load_scene

    sc = load_scene(case_dir / "scene.yaml")
    runs, left_out = completed_seeds(case_dir)
    with tempfile.TemporaryDirectory() as tmp:
        dem.analyse_runs(runs, dem.Settings.from_scene(sc, SpanwiseSpec()), tmp)
        dem_ts = pd.read_csv(Path(tmp) / "timeseries.csv")
    rows = []
    for label, path in sets.items():
        model_sc = sc.with_parameter_set(path)
        result = run(model_sc, h_min=matched_h_min(dem_ts, model_sc.params["phi_max"]))
        errors = timeseries_errors(model_at_dem_times(result.timeseries(), dem_ts), dem_ts, model_sc.species_names)
        rows.append({"case": case_dir.name, "set": label, "seeds": len(runs),
                     "seeds_left_out": " ".join(left_out), "t_end": float(dem_ts["t"].max()),
                     "v_avg_rel": errors["v_avg_rel"], "h_rel": errors["h_rel"],
                     # the DEM's seed spread beside them (several seeds only; NaN with one)
                     "v_avg_sd_rel": errors.get("v_avg_sd_rel", float("nan")),
                     "h_sd_rel": errors.get("h_sd_rel", float("nan")),
                     "ycom_rms_max": max(errors[f"ycom_rms_{s}"] for s in model_sc.species_names),
                     "mu_m": model_sc.params["mu_m"], "I0": model_sc.params["I0"]})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", required=True, type=Path, help="parameter set file (YAML)")
    ap.add_argument("--after", required=True, type=Path, help="parameter set file (YAML)")
    ap.add_argument("--csv", type=Path, help="also write the rows here")
    ap.add_argument("cases", nargs="+", type=Path, help="results/<case> folders with finished DEM runs")
    args = ap.parse_args(argv)
    sets = {"before": args.before, "after": args.after}
    for label, path in sets.items():          # every input checked before any work
        if not path.is_file():
            _refuse(str(path), f"--{label}", "no such parameter set file")
    for case in args.cases:
        if not (case / "scene.yaml").is_file():
            _refuse(str(case), "scene.yaml", "not a case's results folder (no resolved scene)")
        if not completed_seeds(case)[0]:
            _refuse(str(case / "dem"), "seed*/finished.txt", "no finished DEM run")

    import pandas as pd

    from analysis.dem.tables import RunError
    from scene import SceneError
    from scene.dump import DumpError

    try:
        table = pd.DataFrame([row for case in args.cases for row in case_errors(case, sets)])
    except (SceneError, RunError, DumpError) as exc:      # a bad set or scene, a damaged run
        print(f"error: {exc}", file=sys.stderr)
        return 2
    with pd.option_context("display.width", 200, "display.float_format", "{:.3g}".format):
        print(table.to_string(index=False))
    if args.csv:
        table.to_csv(args.csv, index=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
