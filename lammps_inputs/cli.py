"""``python -m lammps_inputs SCENE.yaml [--case NAME] [--variant small|paper] --seed 1 -o DIR [--run] [--ranks N]``

Writes the DEM deck of one scene case into DIR and, with ``--run``, runs (or resumes) it.
Exit codes: 0 done, 2 bad input (one line naming the file, the field and the reason, before
anything is written), 3 LAMMPS failed (its ERROR line). The deck is written into a temporary
sibling folder and renamed into place when complete; it replaces only an earlier deck that
never ran (recognised by its manifest, scene.outputs). A run then works in DIR (its restart
files let a killed run resume) and ``dem.json`` says whether it is complete; a deck is never
written over a run, finished or started: ``--run`` with the same scene and seed resumes it.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import scene
from scene.cli import ArgumentParser, guarded, positive_int
from scene.outputs import COMMAND_LINE

from .deck import build_deck, deck_key
from .layout import check_scene
from .run import LammpsError, run_deck, run_state

#: files of a deck, refused as folders in DIR
OUTPUTS = ("in.chute", "in.contact", "in.flow", "in.resume", "data.init", "dem.json")
#: the output kinds (scene.outputs manifest) of a chute deck and a plane-shear deck
DECK_KIND, SHEAR_DECK_KIND = "dem-deck", "shear-deck"


def build_parser() -> ArgumentParser:
    ap = ArgumentParser(prog="python -m lammps_inputs", description=__doc__.splitlines()[2])
    ap.add_argument("scene", help="scene YAML file")
    ap.add_argument("--case", help="case name when the file holds several")
    ap.add_argument("--variant", choices=scene.VARIANTS, default="small",
                    help="small (default scale: 8 x 8 base, 15 deep, t_end 400; scenes may set their own) or paper")
    ap.add_argument("--seed", type=positive_int, default=1, help="LAMMPS random seed (>= 1)")
    ap.add_argument("-o", "--out", required=True, help="run directory")
    ap.add_argument("--run", action="store_true", help="run the deck (resumes from the newest restart)")
    ap.add_argument("--ranks", type=positive_int, default=None, help="MPI ranks (default: dem.mpi_ranks / by size)")
    ap.add_argument("--lmp", default="lmp", help="LAMMPS executable")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a scene field, e.g. --set dem.contact.kn=2e4")
    return ap


def main(argv: list[str] | None = None) -> int:
    return guarded(lambda: _main(argv))


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    overrides = scene.parse_overrides(args.set)
    with scene.overrides_named(overrides):       # a refused --set value names the command line
        return _deck_main(args, overrides)


def _deck_main(args, overrides) -> int:
    sc = scene.load_scene(args.scene, case=args.case, overrides=overrides)
    if sc.kind == "shear":
        scene.check_overrides_applied(sc, overrides)
        return _shear_main(args, sc)
    # the variant's box, depth and duration (dem.small overrides reach them), the other overrides on top
    sc = scene.load_case(args.scene, sc.name, args.variant, overrides)
    scene.check_overrides_applied(sc, overrides)
    check_scene(sc)
    _require_lmp(args.lmp)
    out = Path(args.out)
    # a directory with a deck of the same scene and seed is resumed, not rebuilt
    resume = args.run and (out / "dem.json").is_file() and _same_deck(out / "dem.json", sc, args.seed)
    if not resume:
        _refuse_a_run(out, args)
        out = scene.check_output_dir(out, OUTPUTS, kind=DECK_KIND, inputs=[args.scene])
        with scene.atomic_output_dir(out, kind=DECK_KIND) as tmp:
            info = build_deck(sc, args.seed, tmp, lmp=args.lmp)
        print(f"lammps_inputs: wrote {out}/in.chute: {info.n_flowing} flowing spheres {info.counts}, "
              f"dt = {info.dt:.6g} (shortest collision time {info.collision_time:.6g}), "
              f"{info.end_step} steps after the tilt", flush=True)
    if args.run:
        res = _run_or_report(run_deck, args.out, ranks=args.ranks, lmp=args.lmp)
        if res is None:
            return 3
        print(f"lammps_inputs: {args.out} complete (resumed from step {res.resumed_from})" if res.resumed_from
              is not None else f"lammps_inputs: {args.out} complete", flush=True)
    return 0


def _refuse_a_run(out: Path, args) -> None:
    """Refuse to write a deck over a run (finished or started): its frames and restarts are
    hours of LAMMPS; resuming it (``--run`` with its own scene, case, variant and seed) is the
    only way into it."""
    state = run_state(out)
    if state is None:
        return
    what = ("a finished DEM run (dem.json complete: true)" if state == "finished"
            else "a started DEM run (its log, frames or restarts)")
    how = "the same" if args.run else "--run and the same"
    raise scene.SceneError(COMMAND_LINE, "-o", f"'{out}' holds {what}; a deck is never written over a run: "
                           f"resume it with {how} scene, case, variant and seed, or give another folder")


def _require_lmp(lmp: str) -> None:
    """Refuse a LAMMPS executable that is neither a file nor on PATH (a user's mistake: exit 2)."""
    if shutil.which(lmp) is None:
        raise scene.SceneError("<command line>", "--lmp", f"no LAMMPS executable '{lmp}' (not a file, not on PATH)")


def _run_or_report(run, *args, **kwargs):
    """``run(*args, **kwargs)``; a LAMMPS failure is printed as one ``error:`` line and gives None
    (the caller exits 3)."""
    try:
        return run(*args, **kwargs)
    except LammpsError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None


def _shear_main(args, sc) -> int:
    """A ``kind: shear`` scene: the plane-shear deck (lammps_inputs.shear_deck; one size, no variant)."""
    from .shear_deck import DECK_FILE, build_shear_deck, check_shear_scene, run_shear_deck

    check_shear_scene(sc)
    _require_lmp(args.lmp)
    _refuse_a_run(Path(args.out), args)
    out = scene.check_output_dir(args.out, (DECK_FILE, "in.contact", "data.init", "dem.json"), kind=SHEAR_DECK_KIND,
                                 inputs=[args.scene])
    with scene.atomic_output_dir(out, kind=SHEAR_DECK_KIND) as tmp:
        meta = build_shear_deck(sc, args.seed, tmp, lmp=args.lmp)
    print(f"lammps_inputs: wrote {out}/{DECK_FILE}: {meta['n_atoms']['flowing']} flowing spheres, walls "
          f"{meta['n_atoms']['bottom_wall']} + {meta['n_atoms']['top_wall']}, V = {meta['shear']['velocity']:.4g}, "
          f"{meta['end_step']} sheared steps", flush=True)
    if args.run:
        if _run_or_report(run_shear_deck, args.out, lmp=args.lmp, ranks=args.ranks or 1) is None:
            return 3
        print(f"lammps_inputs: {args.out} complete", flush=True)
    return 0


def _same_deck(meta_path: Path, sc, seed) -> bool:
    import json

    try:
        return json.loads(meta_path.read_text()).get("deck_key") == deck_key(sc, seed)
    except (OSError, ValueError):
        return False          # an unreadable dem.json: build the deck afresh


if __name__ == "__main__":
    sys.exit(main())
