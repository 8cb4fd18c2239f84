"""Benchmark: read and bin gzipped LAMMPS dumps; prints particle-frames per second.

Target (the analysis issue): at least 2 million particle-frames per second on one core,
reading gzipped ``dump custom`` files and binning them into depth profiles (exact sphere
volumes per species, velocity), as ``analysis.dem.tables.bin_run`` does for a run directory.

The synthetic run is a ternary 2:1.5:1 layer like the paper's 20 x 20 box (about 9000
flowing spheres plus a frozen base), one gzipped file per frame as ``lammps_inputs`` writes
them, values printed with ``%g`` as LAMMPS does. Writing the files is not timed.

    python3 benchmarks/analysis_binning.py [--frames 40] [--atoms 9000] [--keep DIR]

The result is written to ``benchmarks/results/<date>-analysis_binning.json`` (``benchmarks/record.py``;
``--no-record``: not).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from analysis.dem import tables as dem  # noqa: E402
from analysis.dem.synthetic import write_run  # noqa: E402
from scene.dump import dump_files  # noqa: E402


def synthetic_run(directory: Path, frames: int, atoms: int, seed: int = 0) -> Path:
    rng = np.random.default_rng(seed)
    lx = lz = 20.0
    diam = np.array([2.0, 1.5, 1.0])
    n_base = int(lx * lz)
    species = rng.integers(0, 3, atoms)
    d = diam[species]
    # the base is frozen, as in a real run (the frame checks refuse a base sphere that moves)
    base_x, base_y, base_z = rng.random(n_base) * lx, rng.random(n_base) * 0.5, rng.random(n_base) * lz
    steps = []
    for k in range(frames):
        y = 1.0 + rng.random(atoms) * 28.0
        atoms_k = {
            "type": np.concatenate([species + 1, np.full(n_base, 4)]),
            "radius": np.concatenate([0.5 * d, np.full(n_base, 0.5)]),
            "x": np.concatenate([rng.random(atoms) * lx, base_x]),
            "y": np.concatenate([y, base_y]),
            "z": np.concatenate([rng.random(atoms) * lz, base_z]),
            "vx": np.concatenate([0.1 * y + rng.normal(0, 0.1, atoms), np.zeros(n_base)]),
            "vy": np.concatenate([rng.normal(0, 0.1, atoms), np.zeros(n_base)]),
            "vz": np.concatenate([rng.normal(0, 0.1, atoms), np.zeros(n_base)]),
        }
        steps.append((100000 * k, atoms_k))
    sp = [{"name": n, "d": float(dd), "type": i + 1} for i, (n, dd) in enumerate(zip("LMS", diam))]
    return write_run(directory, sp, steps, np.array([[0, lx], [-1.0, 40.0], [0, lz]]), base_type=4,
                     base_surface_y=0.5, dt=1e-4, gz=True)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--frames", type=int, default=40)
    p.add_argument("--atoms", type=int, default=9000)
    p.add_argument("--repeat", type=int, default=3, help="best of this many passes")
    p.add_argument("--keep", help="write the run here (and keep it) instead of a temporary directory")
    record.add_arguments(p)
    args = p.parse_args(argv)
    with record.Recorder("analysis_binning", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    tmp = None
    if args.keep:
        root = Path(args.keep)
    else:
        tmp = tempfile.TemporaryDirectory()
        root = Path(tmp.name)
    run = root / "run"
    if not (run / "dem.json").is_file():
        synthetic_run(run, args.frames, args.atoms)
    files = [path for _, path in dump_files(run)]
    size = sum(f.stat().st_size for f in files)
    best_wall = best_cpu = 0.0
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        binned = dem.bin_run(run, 0.5)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        n = int(len(binned.times) * (args.atoms + 400))
        best_wall, best_cpu = max(best_wall, n / wall), max(best_cpu, n / cpu)
    load = os.getloadavg()[0]
    print(f"{len(files)} gzipped frames, {args.atoms + 400} atoms each ({size / 1e6:.1f} MB compressed), "
          f"load average {load:.1f} on {os.cpu_count()} cores")
    print(f"read + bin, wall clock: {best_wall / 1e6:.2f} million particle-frames/s (best of {args.repeat})")
    print(f"read + bin, CPU time of this single-threaded process: {best_cpu / 1e6:.2f} million particle-frames/s")
    print("target: 2.00 million particle-frames/s on one core:", "MET" if best_cpu >= 2e6 else "NOT MET",
          "(CPU time; wall clock equals it on an idle core)")
    rec.figures.update({"frames": len(files), "atoms_per_frame": args.atoms + 400, "repeat": args.repeat,
                        "million_particle_frames_per_s_wall": round(best_wall / 1e6, 3),
                        "million_particle_frames_per_s_cpu": round(best_cpu / 1e6, 3)})
    if tmp is not None:
        tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
