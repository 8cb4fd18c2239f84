"""``python -m lammps_inputs SCENE.yaml [--case NAME] [--variant small|paper] --seed 1 -o DIR [--run] [--ranks N]``

Writes the DEM deck of one scene case into DIR and, with ``--run``, runs (or resumes) it.
Exit codes: 0 done, 2 bad scene (message names the field), 3 LAMMPS failed (its ERROR line).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import scene

from .deck import build_deck, deck_key
from .run import LammpsError, run_deck


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m lammps_inputs", description=__doc__.splitlines()[2])
    ap.add_argument("scene", help="scene YAML file")
    ap.add_argument("--case", help="case name when the file holds several")
    ap.add_argument("--variant", choices=scene.VARIANTS, default="small",
                    help="small (default scale: 8 x 8 base, 15 deep, t_end 400; scenes may set their own) or paper")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("-o", "--out", required=True, help="run directory")
    ap.add_argument("--run", action="store_true", help="run the deck (resumes from the newest restart)")
    ap.add_argument("--ranks", type=int, default=None, help="MPI ranks (default: dem.mpi_ranks / by size)")
    ap.add_argument("--lmp", default="lmp", help="LAMMPS executable")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a scene field, e.g. --set dem.contact.kn=2e4")
    args = ap.parse_args(argv)
    try:
        sc = scene.load_scene(args.scene, case=args.case, overrides=scene.parse_overrides(args.set))
        sc = sc.at_variant(args.variant)
        out = Path(args.out)
        meta = out / "dem.json"
        # a directory with a deck of the same scene and seed is resumed, not rebuilt
        if not (args.run and meta.is_file() and _same_deck(meta, sc, args.seed)):
            info = build_deck(sc, args.seed, out, lmp=args.lmp)
            print(f"lammps_inputs: wrote {out}/in.chute: {info.n_flowing} flowing spheres {info.counts}, "
                  f"dt = {info.dt:.6g} (shortest collision time {info.collision_time:.6g}), "
                  f"{info.end_step} steps after the tilt", flush=True)
    except scene.SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.run:
        try:
            res = run_deck(args.out, ranks=args.ranks, lmp=args.lmp)
        except LammpsError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 3
        print(f"lammps_inputs: {args.out} complete (resumed from step {res.resumed_from})" if res.resumed_from
              is not None else f"lammps_inputs: {args.out} complete", flush=True)
    return 0


def _same_deck(meta_path, sc, seed) -> bool:
    import json
    return json.loads(meta_path.read_text()).get("deck_key") == deck_key(sc, seed)


if __name__ == "__main__":
    sys.exit(main())
