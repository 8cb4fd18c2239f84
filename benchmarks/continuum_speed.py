"""Speed of the continuum solver on tern-1.5, against a 4x refined run and a pdepe-style baseline.

Targets (the continuum speed issue, #16):
1. tern-1.5 (config/scenes/tern-1.5.yaml: ternary 1.5:1.25:1, 1/3 each, 25 deg, 28 d deep,
   well mixed) to t = 5000 in at most 0.15 s on one core, at a y_com error of at most 1e-3 d
   against a 4x refined run (4x the cells, rtol 1e-7, atol 1e-10). The scene defaults aim at
   5e-4 d on every paper scene (``--cells 128 --refinement 2 --rtol 3e-4`` is the cheaper point
   at 1e-3 d: 8e-4 d with half the RHS evaluations of the old default);
2. the same problem solved the way a pdepe user would: method of lines, scipy's BDF with a
   dense finite-difference Jacobian (``continuum.solver.DenseBDF``: no ``jac``, no
   ``jac_sparsity``), at equal error; ours at least 10x faster. ``benchmarks/pdepe_peer.py``
   runs the real peer (pde1dm under Octave) on its own problem.

The baseline integrates the *same* semi-discrete system (``System.rhs``: same grid, same
finite volumes, same closures), called one state at a time, so its error equals ours by
construction (the script prints it to show this); what differs is only how the Jacobian is
formed and factorised: ``n`` RHS calls and a dense LU per Jacobian, against one batched RHS
call over ``3 n_vars`` coloured perturbations and scipy's sparse LU. Times are the
median (and minimum) of several repeats after a warm-up, wall clock and the process's CPU
time; each covers the whole ``continuum.run`` call (set-up and output assembly included).
Pin to one core for the target: ``taskset -c 0 python3 ...``; on a shared machine the CPU time
is the steadier figure, and the script prints ``uptime``'s load with its numbers.

    python3 benchmarks/continuum_speed.py [--quick] [--repeats 5] [--cells N] [--rtol R] [--refinement X]

With ``--against REF`` it only times: this tree (with the numerics given) and commit REF (a
git worktree, at its own scene defaults) alternate, ``--rounds`` times, each a fresh process
timing 9 runs after a warm-up; it prints each round's minimum and median CPU time and the
ratio of the medians of the minima. On a machine whose speed drifts (here by up to 1.5x
within minutes) that ratio is the steady figure: e.g. ``--against d768c00`` compares with the
code and defaults of when #16 was filed, whose 0.49 s the 0.15 s target is set against;
``--same-numerics`` gives REF the same numerics (a change of code alone); ``--scene
tern-1.5-30`` times another scene file's first case (each tree's own file and defaults).

The result is written to ``benchmarks/results/<date>-continuum_speed.json`` (``benchmarks/record.py``;
``--no-record``: not).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import timeit
from pathlib import Path

import numpy as np

import record
from record import load_average

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from continuum import run  # noqa: E402
from continuum.solver import DenseBDF  # noqa: E402
from continuum.studies import ATOL_PER_RTOL  # noqa: E402
from continuum.system import build_system  # noqa: E402
from scene import read_scene_file  # noqa: E402

SCENE = ROOT / "config" / "scenes" / "tern-1.5.yaml"
#: tolerances of the refined reference: its time error (~1e-7 d) is far below the target; the
#: stiff start-up on a 4x grid makes rtol 1e-8 cost several minutes
REF_RTOL, REF_ATOL = 1e-7, 1e-10


#: one tree's timing, run in a fresh process with that tree first on PYTHONPATH (argv: scene file, numerics as JSON)
TIMING = """
import json, sys, time
from continuum import run
from scene import read_scene_file
sc = read_scene_file(sys.argv[1], overrides={"model": {"numerics": json.loads(sys.argv[2])}})[0]
run(sc)
cpu = []
for _ in range(9):
    start = time.process_time()
    result = run(sc)
    cpu.append(time.process_time() - start)
cpu.sort()
print(json.dumps({"min": cpu[0], "median": cpu[4], "rhs": int(result.stats["rhs_evaluations"])}))
"""


def alternate(ref: str, numerics: dict, rounds: int, same_numerics: bool = False,
              scene: str = "tern-1.5", rec=None) -> int:
    """Time this tree (``numerics``) and commit ``ref`` (its defaults, or the same ``numerics``) in
    alternation on the first case of ``config/scenes/<scene>.yaml`` (each tree's own file); print
    the ratio."""
    import json
    import statistics
    import subprocess
    import tempfile

    from worktrees import worktree

    try:
        with tempfile.TemporaryDirectory() as tmp:
            trees = {"this tree": (ROOT, numerics), ref: (worktree(ref, Path(tmp)), numerics if same_numerics else {})}
            mins = {label: [] for label in trees}
            for k in range(rounds):
                for label, (tree, num) in trees.items():
                    out = subprocess.run([sys.executable, "-c", TIMING, str(tree / "config" / "scenes" / f"{scene}.yaml"),
                                          json.dumps(num)], env=dict(os.environ, PYTHONPATH=str(tree)),
                                         cwd=tree, capture_output=True, text=True, check=True)   # cwd: -c puts it first on sys.path
                    t = json.loads(out.stdout.strip().splitlines()[-1])
                    mins[label].append(t["min"])
                    if rec is not None:
                        rec.figures.setdefault("rounds", []).append(
                            {"round": k + 1, "tree": label, "cpu_min_s": t["min"], "cpu_median_s": t["median"],
                             "rhs": t["rhs"], "load": load_average()})
                    print(f"round {k + 1}: {label:>10}: CPU min {t['min']:.4f} s, median {t['median']:.4f} s, "
                          f"{t['rhs']} RHS (load {load_average()})")
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "prune"], check=False)   # the worktree went with tmp
    ours, theirs = (statistics.median(mins[label]) for label in trees)
    print(f"median of the minima: this tree {ours:.4f} s, {ref} {theirs:.4f} s: ratio {ours / theirs:.3f}")
    if rec is not None:
        rec.figures.update({"scene": scene, "against": ref, "same_numerics": same_numerics, "numerics": numerics,
                            "median_min_cpu_s": {"this tree": ours, ref: theirs}, "ratio": round(ours / theirs, 4)})
    return 0


def load(t_end: float | None, numerics: dict | None = None):
    overrides = {"model": {"numerics": numerics or {}}}
    if t_end is not None:
        overrides["t_end"] = t_end
    return read_scene_file(SCENE, overrides=overrides)[0]


def timed(fn, repeats: int):
    """({"wall", "wall_min", "cpu"}: medians and minimum in s, last result) of ``repeats`` calls after one warm-up."""
    result = fn()
    walls, cpus = [], []
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        result = fn()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return {"wall": float(np.median(walls)), "wall_min": float(min(walls)), "cpu": float(np.median(cpus))}, result


def dense_fd_run(sc):
    """pdepe-style: method of lines on the same finite volumes, scipy BDF with a dense FD Jacobian."""
    result = run(sc, integrator=DenseBDF())
    # scipy's dense difference Jacobian calls the RHS once per column
    result.stats["jacobian_column_calls"] = result.stats["jacobian_evaluations"] * build_system(sc).size
    return result


def rhs_costs(sc, state):
    """Microseconds per single RHS and milliseconds per banded Jacobian at a given state."""
    system = build_system(sc)
    y = system.pack(state.f[-1], state.v[-1])
    # as in a run: the dilatancy sweeps start from a nearby state's phi
    start = system.rhs(y * (1.0 + 1e-6), return_fields=True)[1]["phi_c"]
    rhs = min(timeit.repeat(lambda: system.rhs(y, start=start), number=200, repeat=5)) / 200
    jac = min(timeit.repeat(lambda: system.jacobian(y, start=start), number=50, repeat=5)) / 50
    return rhs * 1e6, jac * 1e3


def error(result, ref) -> np.ndarray:
    if result.t.shape != ref.t.shape or np.max(np.abs(result.t - ref.t)) > 1e-9:
        raise RuntimeError("runs have different output times")
    return np.max(np.abs(result.y_com() - ref.y_com()), axis=0)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="t_end = 300, 1 repeat, 2x refined reference: a smoke run, not the targets")
    p.add_argument("--repeats", type=int, default=5, help="timed repeats of our solver (baseline: fewer)")
    p.add_argument("--cells", type=int, default=None, help="override model.numerics.cells")
    p.add_argument("--rtol", type=float, default=None, help="override model.numerics.rtol")
    p.add_argument("--refinement", type=float, default=None, help="override model.numerics.surface_refinement")
    p.add_argument("--face-order", type=int, choices=(2, 4), default=None, help="override model.numerics.face_order")
    p.add_argument("--dilatancy-jacobian", choices=("frozen", "exact"), default=None,
                   help="override model.numerics.dilatancy_jacobian")
    p.add_argument("--no-baseline", action="store_true", help="skip the dense-Jacobian baseline")
    p.add_argument("--against", metavar="REF", help="only time, alternating with commit REF at its own defaults")
    p.add_argument("--rounds", type=int, default=4, help="alternations with --against")
    p.add_argument("--same-numerics", action="store_true", help="with --against: REF with these numerics too (a code A/B)")
    p.add_argument("--scene", default="tern-1.5", help="with --against: the scene file (config/scenes/<scene>.yaml) timed")
    record.add_arguments(p)
    args = p.parse_args(argv)
    with record.Recorder("continuum_speed", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    t_end = 300.0 if args.quick else None
    repeats = 1 if args.quick else max(1, args.repeats)
    numerics = {k: v for k, v in (("cells", args.cells), ("rtol", args.rtol),
                                  ("surface_refinement", args.refinement),
                                  ("face_order", args.face_order),
                                  ("dilatancy_jacobian", args.dilatancy_jacobian))
                if v is not None}
    if args.rtol is not None:
        numerics["atol"] = args.rtol * ATOL_PER_RTOL      # as the scene defaults and the study
    if args.against:
        return alternate(args.against, numerics, max(1, args.rounds), args.same_numerics, args.scene, rec)
    sc = load(t_end, numerics)
    num = sc.model["numerics"]
    factor = 2 if args.quick else 4
    ref_num = {**numerics, "cells": factor * num["cells"], "rtol": REF_RTOL, "atol": REF_ATOL}
    names = sc.species_names

    print(f"tern-1.5 to t = {sc.t_end:g}: {num['cells']} cells, surface_refinement {num['surface_refinement']:g}, "
          f"rtol {num['rtol']:g}, atol {num['atol']:g}, eps {sc.model['shear_rate_regularisation']:g}")
    start = time.perf_counter()
    ref = run(load(t_end, ref_num))
    print(f"reference: {factor}x refined, {ref_num['cells']} cells, rtol {REF_RTOL:g}, atol {REF_ATOL:g}: "
          f"{time.perf_counter() - start:.1f} s, "
          f"{ref.stats['rhs_evaluations']} RHS, {ref.stats['jacobian_evaluations']} Jacobians; "
          f"y_com(t_end) = " + ", ".join(f"{n} {y:.4f}" for n, y in zip(names, ref.y_com()[-1])))

    print(f"load average before: {load_average()}")
    times, ours = timed(lambda: run(sc), repeats)
    wall = times["wall"]
    err = error(ours, ref)
    rhs_us, jac_ms = rhs_costs(sc, ours)
    s = ours.stats
    print(f"ours:      wall {wall:.3f} s (median of {repeats}; min {times['wall_min']:.3f} s), CPU {times['cpu']:.3f} s "
          f"(median); {s['rhs_evaluations']} RHS + {s['jacobian_evaluations']} "
          f"banded Jacobians, {s['lu_decompositions']} LU; one RHS {rhs_us:.0f} us, one Jacobian {jac_ms:.2f} ms")
    print("           max |y_com - ref| over time: " + ", ".join(f"{n} {e:.2e}" for n, e in zip(names, err)) + " d")
    print(f"           sum f - 1: {s['sum_f_error']:.1e}, inventory drift: {s['inventory_drift']:.1e}, "
          f"f in [{min(s['f_min']):.2e}, {max(s['f_max']):.6f}]")
    ok_time, ok_err = wall <= 0.15, float(err.max()) <= 1e-3
    rec.figures.update({"scene": "tern-1.5", "t_end": sc.t_end, "numerics": dict(num), "quick": args.quick,
                        "wall_s": wall, "wall_min_s": times["wall_min"], "cpu_s": times["cpu"],
                        "rhs": int(s["rhs_evaluations"]), "jacobians": int(s["jacobian_evaluations"]),
                        "y_com_error": float(err.max()), "rhs_us": rhs_us, "jacobian_ms": jac_ms})
    print(f"target 1:  wall <= 0.15 s: {'PASS' if ok_time else 'FAIL'}; error <= 1e-3 d: {'PASS' if ok_err else 'FAIL'}"
          f" (load average after: {load_average()})")

    ok_ratio = True
    if not args.no_baseline:
        base_times, base = timed(lambda: dense_fd_run(sc), 1 if args.quick else max(1, repeats // 2))
        base_wall = base_times["wall"]
        base_err = error(base, ref)
        ratio = base_wall / wall
        print(f"baseline:  method of lines on the same finite volumes (System.rhs, one state per call), "
              f"scipy BDF, dense FD Jacobian")
        print(f"           wall {base_wall:.3f} s (median), CPU {base_times['cpu']:.3f} s, {base.stats['rhs_evaluations']} RHS calls ({base.stats['jacobian_column_calls']} for the "
              f"{base.stats['jacobian_evaluations']} dense Jacobians' columns), {base.stats['lu_decompositions']} LU")
        print("           max |y_com - ref| over time: " + ", ".join(f"{n} {e:.2e}" for n, e in zip(names, base_err))
              + f" d; max |y_com - ours| {np.max(np.abs(base.y_com() - ours.y_com())):.1e} d")
        ok_ratio = ratio >= 10
        rec.figures.update({"baseline_wall_s": base_wall, "baseline_speedup": ratio})
        print(f"target 2:  speed-up {ratio:.1f}x (>= 10x): {'PASS' if ok_ratio else 'FAIL'}")
    if args.quick:
        print("(--quick: short run, the targets refer to t_end = 5000)")
    return 0 if (ok_time and ok_err and ok_ratio) or args.quick else 1


if __name__ == "__main__":
    sys.exit(main())
