"""``python -m continuum SCENE.yaml -o DIR [--case NAME] [--variant small|paper] [--set KEY=VALUE ...]``."""

from __future__ import annotations

import argparse
import sys

from scene import SceneError, load_scene, parse_overrides, write_scene

from .solver import IntegrationError, ModelError, run, write_outputs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m continuum", description=__doc__.split("``")[0] or None)
    parser.add_argument("scene", help="scene YAML file")
    parser.add_argument("-o", "--out", required=True, help="output folder (timeseries.csv, profiles.csv, run.json, scene.yaml)")
    parser.add_argument("--case", help="case name when the file holds several")
    parser.add_argument("--variant", choices=["small", "paper"], help="DEM variant whose depth and duration to use")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override any scene field, e.g. --set model.mu_s=0.38 --set theta=27 --set model.numerics.cells=120")
    parser.add_argument("--h-min", type=float, help="depth at rest (e.g. matched to a DEM run); default: the scene's depth")
    args = parser.parse_args(argv)
    try:
        scene = load_scene(args.scene, case=args.case, overrides=parse_overrides(args.overrides))
        if args.variant:
            scene = scene.at_variant(args.variant)
        result = run(scene, h_min=args.h_min)
    except (SceneError, ModelError, IntegrationError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    paths = write_outputs(result, scene, args.out)
    write_scene(scene, f"{args.out}/scene.yaml")
    s = result.stats
    print(f"{scene.name}: t = {s['t_end']:g} in {s['wall_time_s']:.2f} s, {s['rhs_evaluations']} RHS evaluations, "
          f"{s['cells']} cells, sum f error {s['sum_f_error']:.1e}, inventory error {s['inventory_error']:.1e}; "
          f"{scene.parameters.describe()}; wrote {', '.join(str(p) for p in paths.values())}")
    return 0
