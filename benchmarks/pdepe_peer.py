"""The pdepe-style peer side by side: our model against pde1dm under Octave on the peer problem.

The peer problem (``benchmarks/pdepe_peer_problem/pde1dm_tern.m``, part of the repository):
ternary 1.5:1.25:1, 1/3 each, 25 deg, h = 25 fixed, phi = 0.6 fixed (no dilatancy),
placeholder rheology (``parameter_set: default``), well mixed from rest, t = 0..3000.
pde1dm (a MATLAB-pdepe-compatible solver, what a user of the paper's method would run) solves
it under Octave; our model solves the same scene with ``continuum.run``.

Both sides print the wall time of their solve alone (pde1dm: tic/toc around the ``pde1dm``
call; ours: ``Result.stats["wall_time_s"]``, the integration), so Octave's and Python's start-up
are left out. The runs alternate (peer, ours, peer, ours, ...) so that a change in the load of a
shared machine hits both; the script prints the median of each side, their ratio, both y_com
errors at t = 1000, 2000, 3000 against a tight reference of our solver (576 cells, rtol 1e-8;
``--reference-cells``), and both ranges of f.

Set-up (Octave from Debian; this script does it with ``--install-octave``)::

    apt-get install -y --no-install-recommends octave

Without Octave the script says so and stops (exit code 0, nothing measured).

The peer folder (``--peer-dir``, default ``benchmarks/peers/pdepe-peer``, not part of the
repository) holds ``pde1dm/``, the solver itself
(``git clone https://github.com/wgreene310/pde1dm``, GPL-3.0; measured with its commit 97a21aa).
Without it the script says so and stops (exit code 0, nothing measured).

    python3 benchmarks/pdepe_peer.py [--repeats 3] [--points 81] [--cells 160] [--rtol 1e-4] [--peer-dir DIR]

The result is written to ``benchmarks/results/<date>-pdepe_peer.json`` (``benchmarks/record.py``;
``--no-record``: not).
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import record

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from continuum import run  # noqa: E402
from continuum.studies import ATOL_PER_RTOL  # noqa: E402
from scene import load_scene  # noqa: E402

#: the default peer folder (--peer-dir): pde1dm/ (docstring); not in the repository
PEER_DIR = ROOT / "benchmarks" / "peers" / "pdepe-peer"
#: the peer problem in pdepe form (in the repository)
PROBLEM_DIR = ROOT / "benchmarks" / "pdepe_peer_problem"
INSTALL = ["apt-get", "install", "-y", "--no-install-recommends", "octave"]
TIMES = (1000.0, 2000.0, 3000.0)


def peer_scene(cells: int, rtol: float, atol: float):
    """The peer problem as a scene of ours (h = depth, since phi_fixed = phi_max = 0.6 of the placeholder set)."""
    sp = [{"name": n, "d": d, "fraction": 1.0 / 3.0} for n, d in (("L", 1.5), ("M", 1.25), ("S", 1.0))]
    return load_scene({"name": "pdepe-peer", "species": sp, "theta": 25, "depth": 25.0, "t_end": 3000, "init": "mixed",
                       "output": {"profile_times": [0, 3000]},
                       "model": {"parameter_set": "default", "dilatancy": False, "phi_fixed": 0.6,
                                 "numerics": {"cells": cells, "rtol": rtol, "atol": atol}}})


def ours(cells: int, rtol: float, atol: float) -> dict:
    """One solve of ours: printed solve time, y_com at TIMES, f range."""
    sc = peer_scene(cells, rtol, atol)
    r = run(sc, t_eval=[0.0, *TIMES])
    return {"wall": r.stats["wall_time_s"], "ycom": r.y_com()[1:], "fmin": float(r.f.min()), "fmax": float(r.f.max())}


def peer(points: int, reltol: float | None, workdir: Path, peer_dir: Path = PEER_DIR) -> dict:
    """One pde1dm solve under Octave; its own printed solve time and its JSON result."""
    out = workdir / "peer.json"
    tol = "[]" if reltol is None else repr(reltol)
    paths = f"addpath('{PROBLEM_DIR}'); addpath('{peer_dir / 'pde1dm'}');"
    cmd = ["octave", "--no-gui", "-q", "--eval", f"{paths} pde1dm_tern({points}, {tol}, '{out}')"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    if proc.returncode != 0 or not out.exists():
        raise RuntimeError(f"pde1dm failed (exit {proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    printed = re.search(r"wall=([0-9.]+) s", proc.stdout)
    res = json.loads(out.read_text())
    t = np.asarray(res["t"], dtype=float)
    ycom = np.asarray(res["ycom"], dtype=float)
    rows = [int(np.argmin(np.abs(t - x))) for x in TIMES]
    return {"wall": float(printed.group(1)) if printed else float(res["wall"]), "ycom": ycom[rows],
            "fmin": float(res["fmin"]), "fmax": float(res["fmax"])}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=3, help="alternating pairs of runs (medians are printed)")
    p.add_argument("--points", type=int, default=81, help="pde1dm mesh points (81: about 5e-4 d_s at its default RelTol)")
    p.add_argument("--peer-reltol", type=float, default=None, help="pde1dm RelTol (default: its own, 1e-3)")
    p.add_argument("--cells", type=int, default=160, help="our finite volumes (160: about 4e-4 d_s, below pde1dm at 81 points)")
    p.add_argument("--rtol", type=float, default=1e-4, help="our rtol (atol = rtol x continuum.studies.ATOL_PER_RTOL)")
    p.add_argument("--reference-cells", type=int, default=576, help="cells of the tight reference (rtol 1e-8)")
    p.add_argument("--install-octave", action="store_true", help=f"run `{' '.join(INSTALL)}` first (root)")
    p.add_argument("--peer-dir", type=Path, default=PEER_DIR,
                   help="folder holding pde1dm/ (git clone https://github.com/wgreene310/pde1dm); default "
                        "benchmarks/peers/pdepe-peer")
    record.add_arguments(p)
    args = p.parse_args(argv)
    with record.Recorder("pdepe_peer", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:

    if args.install_octave and shutil.which("octave") is None:
        print("installing Octave from Debian: " + " ".join(INSTALL), flush=True)
        subprocess.run(["apt-get", "update"], check=False)
        subprocess.run(INSTALL, check=False)
    if shutil.which("octave") is None:
        print("Octave is not installed: the peer (pde1dm) cannot run, nothing measured. Install it with\n    "
              + " ".join(INSTALL) + "\nor run this script with --install-octave.")
        return 0
    if not (args.peer_dir / "pde1dm").is_dir():
        print(f"pde1dm is not at {args.peer_dir / 'pde1dm'} (git clone https://github.com/wgreene310/pde1dm; "
              "--peer-dir): nothing measured")
        return 0

    start = time.perf_counter()
    ref = ours(args.reference_cells, 1e-8, 1e-11)
    print(f"reference: ours at {args.reference_cells} cells, rtol 1e-8: {time.perf_counter() - start:.1f} s; "
          f"y_com(3000) = " + ", ".join(f"{n} {y:.5f}" for n, y in zip("LMS", ref["ycom"][-1])), flush=True)

    atol = args.rtol * ATOL_PER_RTOL
    walls = {"peer": [], "ours": []}
    last = {}
    with tempfile.TemporaryDirectory() as tmp:
        ours(args.cells, args.rtol, atol)                  # warm-up (imports, first-call costs)
        for k in range(max(1, args.repeats)):
            last["peer"] = peer(args.points, args.peer_reltol, Path(tmp), args.peer_dir)
            last["ours"] = ours(args.cells, args.rtol, atol)
            for side in walls:
                walls[side].append(last[side]["wall"])
            print(f"pair {k + 1}: pde1dm {walls['peer'][-1]:.3f} s, ours {walls['ours'][-1]:.3f} s", flush=True)

    errors = {side: float(np.max(np.abs(last[side]["ycom"] - ref["ycom"]))) for side in last}
    median = {side: float(np.median(w)) for side, w in walls.items()}
    tol = "default 1e-3" if args.peer_reltol is None else f"{args.peer_reltol:g}"
    print(f"pde1dm: {args.points} points, RelTol {tol}: solve {median['peer']:.3f} s (median of {len(walls['peer'])}), "
          f"max |y_com - ref| at t = 1000-3000 {errors['peer']:.2e} d_s, f in [{last['peer']['fmin']:.3g}, "
          f"{last['peer']['fmax']:.6g}]")
    print(f"ours:   {args.cells} cells, rtol {args.rtol:g}: solve {median['ours']:.3f} s (median of {len(walls['ours'])}), "
          f"max |y_com - ref| at t = 1000-3000 {errors['ours']:.2e} d_s, f in [{last['ours']['fmin']:.3g}, "
          f"{last['ours']['fmax']:.6g}]")
    ratio = median["peer"] / median["ours"]
    equal_or_better = errors["ours"] <= errors["peer"]
    bounded = last["ours"]["fmin"] >= 0.0 and last["ours"]["fmax"] <= 1.0
    print(f"ratio (pde1dm / ours): {ratio:.1f}x at {'equal or better' if equal_or_better else 'WORSE'} accuracy; "
          f"our f {'inside' if bounded else 'OUTSIDE'} [0, 1]; target >= 10x: "
          f"{'PASS' if ratio >= 10 and equal_or_better and bounded else 'FAIL'}")
    rec.figures.update({"peer_points": args.points, "peer_reltol": args.peer_reltol, "cells": args.cells,
                        "rtol": args.rtol, "peer_solve_s": median["peer"], "ours_solve_s": median["ours"],
                        "ratio": round(ratio, 2), "peer_y_com_error": errors["peer"], "ours_y_com_error": errors["ours"],
                        "peer_f_range": [last["peer"]["fmin"], last["peer"]["fmax"]],
                        "ours_f_range": [last["ours"]["fmin"], last["ours"]["fmax"]],
                        "pairs": {side: w for side, w in walls.items()}})
    return 0


if __name__ == "__main__":
    sys.exit(main())
