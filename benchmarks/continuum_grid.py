"""Error and cost of one scene's model at several grids and tolerances, against a refined run.

For the first case of a scene file (or ``--case``): a reference at ``--ref-cells`` cells, rtol
1e-7, atol 1e-10 (the scene's other numerics, e.g. its ``face_order``, unless ``--ref-face-order`` or
``--ref-refinement``),
then each ``CELLS[:REFINEMENT[:RTOL[:ORDER[:JACOBIAN]]]]`` point (refinement default 2, rtol
default 1e-4, atol = rtol x 1e-3 as the scene defaults, ORDER the
face order (2 or 4) and JACOBIAN the dilatancy Jacobian (frozen or exact), default the scene's; an
empty field keeps the scene's; ``default``: the scene's own numerics): CPU time (minimum of ``--repeats``),
RHS evaluations, Jacobians and the largest |y_com - reference| over time and species. This is
how a scene's own ``model.numerics`` is chosen (e.g. tern-3's 288 cells).

    python3 benchmarks/continuum_grid.py config/scenes/tern-3.yaml 224 288 352:1.5 [--ref-cells 576]
    python3 benchmarks/continuum_grid.py config/scenes/tern-1.5-30.yaml 352:2:1e-4 288:4:1e-4:4:frozen
    python3 benchmarks/continuum_grid.py config/scenes/tern-1.5-30.yaml 224 --set model.parameter_set=OLD.yaml
    python3 benchmarks/continuum_grid.py config/scenes/tern-2-lnb.yaml default 288:1:1e-4:2 --ref-cells 1152
    python3 benchmarks/continuum_grid.py config/scenes/tern-1.5-30.yaml 352:2:1e-4::frozen 352:4:1e-4::exact

``--set KEY=VALUE`` overrides a scene field for the reference and every point alike (as
``python -m continuum --set``), e.g. another parameter set, to see what a change of the
physics does to a scene's numerical error. The result is written to
``benchmarks/results/<date>-continuum_grid.json`` (``benchmarks/record.py``; ``--no-record``: not).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import record

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from continuum import run  # noqa: E402
from continuum.studies import ATOL_PER_RTOL  # noqa: E402
from scene import SceneError, check_model_run, deep_merge, load_scene, parse_overrides, read_scene_file  # noqa: E402

REF_RTOL, REF_ATOL = 1e-7, 1e-10


def point(text: str) -> dict:
    """``CELLS[:REFINEMENT[:RTOL[:ORDER[:JACOBIAN]]]]`` -> model.numerics overrides; ``default``: none
    (the scene's own); an empty ORDER or JACOBIAN keeps the scene's."""
    if text == "default":
        return {}
    parts = text.split(":")
    try:
        if len(parts) > 5:
            raise ValueError
        rtol = float(parts[2]) if len(parts) > 2 else 1e-4
        numerics = {"cells": int(parts[0]), "surface_refinement": float(parts[1]) if len(parts) > 1 else 2.0,
                    "rtol": rtol, "atol": rtol * ATOL_PER_RTOL}
        if len(parts) > 3 and parts[3]:
            numerics["face_order"] = int(parts[3])
        if len(parts) > 4 and parts[4]:
            numerics["dilatancy_jacobian"] = parts[4]
    except ValueError:
        raise ValueError(f"point {text!r}: expected CELLS[:REFINEMENT[:RTOL[:ORDER[:JACOBIAN]]]] or default") from None
    return numerics


def max_step_text(numerics: dict) -> str:
    """``, max step X`` where a scene caps BDF's step (``model.numerics.max_step`` > 0), else nothing."""
    return f", max step {numerics['max_step']:g}" if numerics["max_step"] > 0 else ""


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene", type=Path)
    p.add_argument("points", nargs="+",
                   help="CELLS[:REFINEMENT[:RTOL[:ORDER[:JACOBIAN]]]] (an empty field: the scene's), "
                        "or default (the scene's numerics)")
    p.add_argument("--case", default=None)
    p.add_argument("--ref-cells", type=int, default=576)
    p.add_argument("--ref-face-order", type=int, choices=(2, 4), default=None,
                   help="face order of the reference (default: the scene's)")
    p.add_argument("--ref-refinement", type=float, default=None,
                   help="surface_refinement of the reference (default: the scene's)")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field for the reference and every point")
    record.add_arguments(p)
    args = p.parse_args(argv)
    with record.Recorder("continuum_grid", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    def scene_at(numerics):
        overrides = deep_merge(fields, {"model": {"numerics": numerics}})
        if args.case:
            return load_scene(args.scene, case=args.case, overrides=overrides)
        return read_scene_file(args.scene, overrides=overrides)[0]

    # every scene (reference and points) checked before any solve: a bad override or point is
    # refused in one line
    try:
        fields = parse_overrides(args.overrides)
        ref_numerics = {"cells": args.ref_cells, "rtol": REF_RTOL, "atol": REF_ATOL}
        if args.ref_face_order:
            ref_numerics["face_order"] = args.ref_face_order
        if args.ref_refinement is not None:
            ref_numerics["surface_refinement"] = args.ref_refinement
        reference = scene_at(ref_numerics)
        points = [scene_at(point(text)) for text in args.points]
        for sc in (reference, *points):
            check_model_run(sc)
    except (SceneError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    start = time.process_time()
    ref = run(reference)
    ref_num = reference.model["numerics"]
    print(f"{args.scene.stem}: reference {args.ref_cells} cells, refinement {ref_num['surface_refinement']:g}, "
          f"face order {ref_num['face_order']}, rtol {REF_RTOL:g}{max_step_text(ref_num)}: "
          f"{time.process_time() - start:.1f} s CPU")
    rec.figures.update({"scene": args.scene.stem, "case": args.case, "reference_cells": args.ref_cells,
                        "reference_numerics": dict(ref_num), "points": []})
    for sc in points:
        cpus = []
        for _ in range(max(1, args.repeats)):
            t0 = time.process_time()
            result = run(sc)
            cpus.append(time.process_time() - t0)
        gap = np.max(np.abs(result.y_com() - ref.y_com()), axis=1)        # over species, per output time
        err, at = float(gap.max()), float(result.t[int(np.argmax(gap))])
        num, s = sc.model["numerics"], result.stats
        print(f"  {num['cells']:4d} cells, refinement {num['surface_refinement']:g}, rtol {num['rtol']:g}, "
              f"face order {num['face_order']}, "
              f"{num['dilatancy_jacobian']} dilatancy Jacobian{max_step_text(num)}: "
              f"CPU {min(cpus):.3f} s, {s['rhs_evaluations']} RHS, {s['jacobian_evaluations']} Jacobians, "
              f"max |y_com - ref| {err:.2e} d_s (at t = {at:g})", flush=True)
        rec.figures["points"].append({"numerics": dict(num), "cpu_s": round(min(cpus), 4),
                                      "rhs": int(s["rhs_evaluations"]), "jacobians": int(s["jacobian_evaluations"]),
                                      "y_com_error": err, "at_t": at})
    return 0


if __name__ == "__main__":
    sys.exit(main())
