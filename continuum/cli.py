"""``python -m continuum SCENE.yaml -o DIR [--case NAME] [--variant small|paper] [--set KEY=VALUE ...]``.

Exit codes: 0 done, 2 bad input (one line naming the file, the field and the reason, before
anything runs), 3 the integration failed. The output folder is written whole or not at all.
"""

from __future__ import annotations

import sys
from pathlib import Path

from scene import (atomic_output_dir, check_model_run, check_output_dir, check_overrides_applied, load_case, load_scene,
                   overrides_named, parameter_set_file, parse_overrides, write_scene)
from scene.cli import ArgumentParser, guarded, positive_float, refuse

from .ranges import check_numerical_range
from .solver import IntegrationError, ModelError, run, write_outputs

#: what the command writes into its output folder
OUTPUTS = ("timeseries.csv", "profiles.csv", "run.json", "scene.yaml")
#: its kind of output (scene.outputs: the manifest; only a previous model run is replaced)
OUTPUT_KIND = "model"


def scene_inputs(scene) -> list[Path]:
    """Files a scene reads beside its own: an init table, a given flow table, a parameter set given as a file."""
    found = []
    if isinstance(scene.init, dict) and scene.init.get("table"):
        found.append(Path(scene.init["table"]))
    if scene.model.get("given_flow"):
        found.append(Path(scene.model["given_flow"]))
    pset = parameter_set_file(str(scene.model.get("parameter_set", "")), Path(str(scene.origin)).parent)
    return found + ([pset] if pset is not None else [])


def build_parser() -> ArgumentParser:
    parser = ArgumentParser(prog="python -m continuum", description=__doc__.split("``")[1])
    parser.add_argument("scene", help="scene YAML file")
    parser.add_argument("-o", "--out", required=True, help="output folder (timeseries.csv, profiles.csv, run.json, scene.yaml)")
    parser.add_argument("--case", help="case name when the file holds several")
    parser.add_argument("--variant", choices=["small", "paper"], help="DEM variant whose depth and duration to use")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override any scene field, e.g. --set model.mu_s=0.38 --set theta=27 --set model.numerics.cells=120")
    parser.add_argument("--h-min", type=positive_float,
                        help="depth at rest (e.g. matched to a DEM run); default: the scene's depth")
    return parser


def main(argv: list[str] | None = None) -> int:
    return guarded(lambda: _main(argv))


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    overrides = parse_overrides(args.overrides)
    with overrides_named(overrides):          # a refused --set value names the command line
        scene = load_scene(args.scene, case=args.case, overrides=overrides)
        if args.variant:
            # the variant's depth and duration (dem.small overrides reach them), the other overrides on top
            scene = load_case(args.scene, scene.name, args.variant, overrides)
        check_overrides_applied(scene, overrides)
        check_model_run(scene, h_min=args.h_min)
        check_numerical_range(scene)           # an extreme value the numerics cannot take
    # the scene file, and its init table, given flow and parameter set when it names files, are inputs
    out = check_output_dir(args.out, OUTPUTS, kind=OUTPUT_KIND, inputs=[args.scene, *scene_inputs(scene)])
    for note in scene.notes:
        print(f"{scene.name}: {note}", file=sys.stderr)
    try:
        result = run(scene, h_min=args.h_min)
    except ModelError as exc:
        return refuse(str(exc))
    except IntegrationError as exc:
        print(f"error: {scene.origin}: {scene.name}: {exc}", file=sys.stderr)
        return 3
    with atomic_output_dir(out, kind=OUTPUT_KIND) as tmp:
        paths = write_outputs(result, scene, tmp)
        write_scene(scene, tmp / "scene.yaml")
    s = result.stats
    written = ", ".join(str(out / Path(p).name) for p in paths.values())
    print(f"{scene.name}: t = {s['t_end']:g} in {s['wall_time_s']:.2f} s, {s['rhs_evaluations']} RHS evaluations, "
          f"{s['cells']} cells, sum f error {s['sum_f_error']:.1e}, inventory error {s['inventory_error']:.1e}; "
          f"{scene.parameters.describe()}; wrote {written}")
    return 0
