"""Probe: the joint mu(I), phi(I) fit from shear runs made by hand and the committed chutes.

    PYTHONPATH=$PWD python scripts/shear_fit_probe.py --shear DIR... [--mixtures DIR...] -o OUT

Each DIR is a run directory (of ``python -m lammps_inputs config/calibration/shear/<file>.yaml
--case <case> -o DIR --run``, or the workflow's ``results/shear/<case>/seed<k>``) whose
``dem.json`` names its scene (looked up in config/calibration/shear/); directories of one scene
are pooled as its seeds. The chute points are the per-angle bulk means recorded in the
committed set (``scene/parameters/calibrated.yaml``, fit.per_angle), their standard errors the
spread over the bulk bins / sqrt(bins) (the set keeps no time blocks), so this is a probe of
what the shear cells add, not a calibration (rule calibration_rheology is). Writes OUT/{rheology.json, rheology_joint.png,
shear_cases.csv[, shear_mixtures.csv, shear_mixtures.json, shear_mixtures.png]}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.calibration import rheology as cal  # noqa: E402
from analysis.calibration.bulk import plain_json  # noqa: E402
from analysis.calibration.settings import Settings  # noqa: E402
from analysis.calibration.figures import joint_rheology_figure, mixture_figure  # noqa: E402
from analysis.figures import save  # noqa: E402
from analysis.calibration.shear import analyse_shear_run, mixture_deviation  # noqa: E402
from scene import read_scene_file  # noqa: E402
from scene.parameter_sets import read_parameter_set_file  # noqa: E402


def scene_of(run_dir: Path):
    name = json.loads((run_dir / "dem.json").read_text())["scene"]
    for path in sorted((ROOT / "config/calibration/shear").glob("*.yaml")):
        for sc in read_scene_file(path):
            if sc.name == name:
                return sc
    raise SystemExit(f"{run_dir}: no shear scene named {name}")


def shear_cases(run_dirs: list[Path], settings: Settings):
    """One (summary, profiles) per scene, its run directories pooled as seeds."""
    by_scene: dict[str, list[Path]] = {}
    for d in run_dirs:
        by_scene.setdefault(json.loads((d / "dem.json").read_text())["scene"], []).append(d)
    out = []
    for dirs in by_scene.values():
        sc = scene_of(dirs[0])
        t_end = float(json.loads((dirs[0] / "dem.json").read_text())["t_end"])    # the run's (the scene may have moved on)
        summary, prof, _ = analyse_shear_run(dirs, sc.species_names, sc.diameters, t_end, settings)
        summary.update(case=sc.name, species=sc.species_names, diameters=sc.diameters)
        out.append((summary, prof))
    return out


def committed_chutes(path: Path):
    """One (summary, profiles) per committed chute angle: its bulk means as its case point."""
    fit = read_parameter_set_file(path)["fit"]
    cases = []
    for a in fit["per_angle"]:
        n = max(int(a["n_bulk_bins"]), 1)
        point = {k: a[k] for k in ("mu", "I", "phi")} | {f"{k}_se": a[f"{k}_sd"] / n ** 0.5 for k in ("mu", "I", "phi")}
        prof = pd.DataFrame({"y": [0.0], "I": [a["I"]], "mu": [a["mu"]], "phi": [a["phi"]], "bulk": [True]})
        cases.append(({**a, "case": a.get("case", a["theta"]), "point": point}, prof))
    return cases


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shear", nargs="+", type=Path, required=True, help="monodisperse shear run directories")
    ap.add_argument("--mixtures", nargs="*", type=Path, default=[], help="mixture shear run directories")
    ap.add_argument("--chutes", type=Path, default=ROOT / "scene/parameters/calibrated.yaml")
    ap.add_argument("--mu-I-max", type=float, default=0.5, help="fit mu(I) to I <= this (the config's default)")
    ap.add_argument("-o", "--out", type=Path, required=True)
    args = ap.parse_args(argv)
    settings = Settings()
    args.out.mkdir(parents=True, exist_ok=True)
    shear = shear_cases(args.shear, settings)
    chutes = committed_chutes(args.chutes)
    res = cal.calibrate_rheology(chutes, 4, shear, args.mu_I_max)
    (args.out / "rheology.json").write_text(json.dumps(plain_json(res), indent=1))
    rows = [{k: s.get(k) for k in ("case", "state", "target_I", "I", "mu", "phi", "P_over_sigma_yy", "n_bulk_bins")}
            | {f"point_{k}": v for k, v in s.get("point", {}).items() if k != "seed_values"}
            | {f"wall_{k}": v for k, v in s.get("wall", {}).items()}
            | {f"lin_{k}": v for k, v in s.get("linearity", {}).items()}
            | {k: s[k][0] for k in ("mu_wall_change", "gap_change", "mu_change", "phi_change") if k in s}
            | {k: s[k] for k in ("sigma_yy_rel", "shear_rate_rel") if k in s} for s, _ in shear]
    pd.DataFrame(rows).to_csv(args.out / "shear_cases.csv", index=False)
    mixtures = shear_cases(args.mixtures, settings) if args.mixtures else []
    points = pd.concat([cal.case_points(chutes, "chute"), cal.case_points(shear, "shear")], ignore_index=True)
    extra = cal.case_points(mixtures, "mixture") if mixtures else None
    save(joint_rheology_figure(points, res["mu_of_I"], res["phi_of_I"], extra, res.get("mu_I_max")),
         str(args.out / "rheology_joint"), ["png"])
    print(json.dumps({k: {"values": res[k]["values"], "sd": res[k]["sd"], "reduced_chi2": res[k].get("reduced_chi2"),
                          "correlation": res[k].get("correlation")} for k in ("mu_of_I", "phi_of_I")}, indent=1))
    print("I range", res["I_range"], "sources", res["sources"], "rejected", res["shear"]["cases_rejected"])
    print("chutes only", json.dumps(res["chutes_only"].get("mu_of_I", {}).get("values")))
    print("misfit ranges", [(r["I_low"], r["source"], round(r["mu_residual"], 3)) for r in res["residuals_by_I"]
                            if r["misfit"]])
    if mixtures:
        table, summary = mixture_deviation(mixtures, res["mu_of_I"], res["phi_of_I"])
        table.to_csv(args.out / "shear_mixtures.csv", index=False)
        (args.out / "shear_mixtures.json").write_text(json.dumps(plain_json(summary), indent=1))
        save(mixture_figure(table, res["mu_of_I"], res["phi_of_I"]), str(args.out / "shear_mixtures"), ["png"])
        print(table.to_string(index=False))
        print(json.dumps(summary["means"], indent=1), "best:", summary.get("best"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
