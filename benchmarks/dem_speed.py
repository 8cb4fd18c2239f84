"""Speed: cost per atom-step of a ternary deck against LAMMPS's own bench/in.chute.

Runs, on this machine in this script:
1. LAMMPS's chute benchmark set-up (32000 monodisperse spheres, data file ``data.chute``:
   ``--bench-data``, gran/hooke/history k_n = 2e5, gamma_n = 50, friction 0.5, dt = 1e-4) on one
   and two ranks;
2. a ``lammps_inputs`` deck of the ternary 1.5:1.25:1 mixture (tern-1.5, small variant:
   8 x 8 base, 15 deep, theta 25), flowed for a while after the tilt, then timed from the
   same restart on one and two ranks.
Prints ns per atom-step (wall time / (steps x atoms)), the ratio ours/theirs on one rank
(target: at most 1.3) and the two-rank speed-ups.

    python benchmarks/dem_speed.py [--quick] [-o benchmarks/out/speed] [--bench-data FILE]

``data.chute`` is LAMMPS's own ``bench/data.chute`` (the ``bench/`` folder of the LAMMPS source,
https://github.com/lammps/lammps); the default is ``benchmarks/peers/lammps-bench-chute/data.chute``
(not part of the repository). The result (both costs per atom-step: the machine's speed) is
written to ``benchmarks/results/<date>-dem_speed.json`` (``benchmarks/record.py``; ``--no-record``: not).
"""

from __future__ import annotations

import argparse
import io
import shutil
import sys
from pathlib import Path

import record

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import scene  # noqa: E402
import lammps_inputs as li  # noqa: E402
from lammps_inputs.run import lammps_command, stream_lammps  # noqa: E402

#: default of --bench-data: LAMMPS's bench/data.chute, put there by the user (docstring)
BENCH_DATA = REPO / "benchmarks" / "peers" / "lammps-bench-chute" / "data.chute"

BENCH_DECK = """\
# LAMMPS bench/in.chute set-up: chute flow of 32000
# atoms with a frozen base at 26 degrees
units           lj
atom_style      sphere
boundary        p p fs
newton          off
comm_modify     vel yes
read_data       {data}
pair_style      gran/hooke/history 200000.0 NULL 50.0 NULL 0.5 0
pair_coeff      * *
neighbor        0.1 bin
neigh_modify    every 1 delay 0
timestep        0.0001
group           bottom type 2
group           active subtract all bottom
neigh_modify    exclude group bottom bottom
fix             1 all gravity 1.0 chute 26.0
fix             2 bottom freeze
fix             3 active nve/sphere
compute         1 all erotate/sphere
thermo_style    custom step atoms ke c_1 vol
thermo          {thermo}
thermo_modify   norm no
run             {steps}
"""


def run_bench(workdir: Path, steps: int, ranks: int, data: Path = BENCH_DATA) -> li.Loop:
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.bench").write_text(BENCH_DECK.format(data=Path(data).resolve(), steps=steps, thermo=steps))
    with open(workdir / f"bench.{ranks}.out", "w") as out:
        rc, error, loops = stream_lammps(lammps_command("in.bench", ranks, "lmp"), workdir, out)
    if rc != 0:
        raise li.LammpsError(error or f"exit {rc}", workdir, rc)
    return loops[-1]


def time_from_restart(src: Path, dst: Path, ranks: int) -> li.Loop:
    """Resume a copy of a finished run from its newest restart; the timed loop."""
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)
    meta = li.read_meta(dst)
    meta["complete"] = False
    (dst / "dem.json").write_text(__import__("json").dumps(meta))
    (dst / "finished.txt").unlink(missing_ok=True)
    with open(dst / "run.out", "w") as out:
        res = li.run_deck(dst, ranks=ranks, out=out)
    return res.loops[-1]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("-o", "--out", default=str(Path(__file__).parent / "out" / "speed"))
    ap.add_argument("--bench-data", type=Path, default=BENCH_DATA,
                    help="LAMMPS's bench/data.chute (the bench/ folder of the LAMMPS source, "
                         "https://github.com/lammps/lammps); default benchmarks/peers/lammps-bench-chute/data.chute")
    record.add_arguments(ap)
    args = ap.parse_args(argv)
    if not args.bench_data.exists():
        print(f"error: {args.bench_data}: no such file: LAMMPS's bench/data.chute (--bench-data)", file=sys.stderr)
        return 2
    with record.Recorder("dem_speed", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    out = Path(args.out)
    bench_steps = 500 if args.quick else 2000
    warm, timed = (10.0, 3.0) if args.quick else (20.0, 10.0)

    # -- ours: tern-1.5 small variant, warmed up after the tilt, timed from the restart at `warm`
    sc = scene.load_scene({
        "name": "tern-1.5-speed", "theta": 25, "depth": 15, "t_end": warm + timed,
        "species": [{"name": "L", "d": 1.5, "fraction": 1 / 3}, {"name": "M", "d": 1.25, "fraction": 1 / 3},
                    {"name": "S", "d": 1.0, "fraction": 1 / 3}],
        "dem": {"small": {"t_end": warm + timed},
                "sampling": {"dump_interval": warm + timed, "restart_interval": warm, "thermo_interval": 1.0},
                "settle": {"max_time": 30.0 if args.quick else 60.0}},
    }).at_variant("small")
    info = li.build_deck(sc, 1, out / "ours")
    print(f"ours: {info.n_flowing} flowing spheres {info.counts}, dt {info.dt:.6g}; settling and "
          f"warming up for {warm:g} time units on 2 ranks ...", flush=True)
    with open(out / "ours" / "run.out", "w") as log:
        li.run_deck(out / "ours", ranks=2, out=log)
    ours = {r: time_from_restart(out / "ours", out / f"ours-{r}", r) for r in (1, 2)}

    # -- theirs
    bench = {r: run_bench(out / "bench", bench_steps, r, args.bench_data) for r in (1, 2)}

    print("\n case                         atoms   steps  ranks  ns/atom-step")
    for name, loops in (("LAMMPS bench/in.chute", bench), ("ours: ternary 1.5:1.25:1", ours)):
        for r, lp in loops.items():
            print(f" {name:27s} {lp.atoms:6d} {lp.steps:7d}  {r:4d}   {lp.ns_per_atom_step:8.1f}")
    ratio = ours[1].ns_per_atom_step / bench[1].ns_per_atom_step
    print(f"\nours / bench on one rank: {ratio:.2f}x (target <= 1.3): {'OK' if ratio <= 1.3 else 'SLOWER THAN TARGET'}")
    print(f"two-rank speed-up: ours {ours[1].ns_per_atom_step / ours[2].ns_per_atom_step:.2f}x, "
          f"bench {bench[1].ns_per_atom_step / bench[2].ns_per_atom_step:.2f}x")
    t_per_hour = 3600.0 / (ours[2].seconds / (ours[2].steps * info.dt))
    print(f"ours on 2 ranks: {t_per_hour:.0f} time units per wall hour "
          f"(t = 1000 in {1000 / t_per_hour * 60:.1f} min)")
    rec.machine["lammps_bench_chute_ns_per_atom_step"] = {r: lp.ns_per_atom_step for r, lp in bench.items()}
    rec.figures.update({"quick": args.quick,
                        "ns_per_atom_step": {"bench": {r: lp.ns_per_atom_step for r, lp in bench.items()},
                                             "ours": {r: lp.ns_per_atom_step for r, lp in ours.items()}},
                        "ours_over_bench_one_rank": round(ratio, 3), "time_units_per_hour_2_ranks": round(t_per_hour, 1)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
