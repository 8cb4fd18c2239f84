"""Command line of the analysis package.

    python -m analysis dem RUN_DIR... [--scene SCENE.yaml [--case C] [--variant small|paper]] [--skip-damaged] -o OUT
    python -m analysis compare --model DIR --dem DIR -o OUT [--name NAME]
    python -m analysis summary COMPARE_DIR... -o OUT
    python -m analysis figures --dem DIR [--model DIR] [--model-dashed DIR] [--run RUN_DIR] -o OUT
    python -m analysis alpha-map --scene SCENE.yaml [--case C] [--phi PHI] [--species NAME] -o OUT

Errors in inputs (scene, dump, run directory, tables, arguments, an output path that is a
file, an input or holds what the subcommand did not write) print one line naming the file and
exit with status 2, before any output is written; a damaged DEM run (analysis.dem.runs) or
table (analysis.compare) is refused the same way. Each output folder is written into a
temporary sibling and renamed into place when complete; it replaces only a folder whose
manifest (scene.outputs) says it holds a previous output of the same subcommand.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
from pathlib import Path
from typing import Sequence

import pandas as pd


def _scene(args):
    from scene import COMMAND_LINE, SceneError, load_scene

    variant = getattr(args, "variant", None)
    if not getattr(args, "scene", None):
        for option, value in (("--case", getattr(args, "case", None)), ("--variant", variant)):
            if value:
                raise SceneError(COMMAND_LINE, option, "picks a case of --scene, and no --scene is given: it would "
                                 "have no effect")
        return None
    sc = load_scene(args.scene, case=args.case)
    # a variant of a model-only scene is refused (scene.Scene.at_variant), not ignored
    return sc.at_variant(variant) if variant else sc


def _refuse_profile_times_beyond_the_run(times, run_dir) -> None:
    """--profile-times outside the run (0 to its last frame) would give no profile: refused."""
    from analysis.dem.runs import RunInfo
    from scene import COMMAND_LINE, SceneError

    info = RunInfo.read(run_dir)
    t_last = float(info.time(info.end_step))
    outside = [t for t in times if t < 0 or t > t_last + 0.5 * info.dt]
    if outside:
        raise SceneError(COMMAND_LINE, "--profile-times", f"times {outside} lie outside the run (t = 0 to {t_last:g}, "
                         f"{info.meta_path}): there is no frame to average")


def cmd_dem(args) -> int:
    from analysis.dem import tables as dem
    from analysis.dem.spanwise import SpanwiseSpec

    spanwise = None if args.no_spanwise else SpanwiseSpec(n_slices=args.slices)
    sc = _scene(args)
    settings = (dem.Settings.from_scene(sc, spanwise, args.skip_damaged) if sc is not None
                else dem.Settings(spanwise=spanwise, skip_damaged=args.skip_damaged))
    changes = {}
    if args.bin_width:
        changes["bin_width"] = args.bin_width
    if args.window:
        changes["window"] = args.window
    if args.profile_times:
        _refuse_profile_times_beyond_the_run(args.profile_times, args.runs[0])
        changes["profile_times"] = tuple(args.profile_times)
    if changes:
        import dataclasses

        settings = dataclasses.replace(settings, **changes)
    meta = dem.analyse_runs(args.runs, settings, args.output)
    skipped = f", {len(meta['skipped_runs'])} damaged run(s) skipped" if meta["skipped_runs"] else ""
    print(f"{len(meta['runs'])} run(s), {meta['frames']} frames{skipped} -> {args.output}")
    return 0


def cmd_compare(args) -> int:
    from .compare import compare

    summary = compare(args.model, args.dem, args.output, args.name)
    print(json.dumps(summary, indent=1))
    return 0


def cmd_summary(args) -> int:
    from .compare import write_summary

    table = write_summary(args.dirs, args.output)
    print(table.to_string(index=False))
    return 0


def _species(dem_dir: Path | None, sc) -> tuple[list[str], list[float]]:
    if sc is not None:
        return list(sc.species_names), list(sc.diameters)
    meta = dem_dir / "dem_analysis.json" if dem_dir else None
    if meta and meta.is_file():
        m = json.loads(meta.read_text())
        return m["species"], m["diameters"]
    raise SystemExit("figures: give --scene or a DEM directory with dem_analysis.json (species and diameters)")


def _read(directory, name):
    if directory is None:
        return None
    path = Path(directory) / name
    if path.is_dir():
        from scene import SceneError

        raise SceneError(str(path), name, "is a folder, not a table")
    return pd.read_csv(path) if path.is_file() else None


def _refuse_idle_figure_options(args, sc) -> None:
    """Refuse a figure option for a figure this call does not draw: it would do nothing."""
    from scene import COMMAND_LINE, SceneError

    if not args.run:
        for option, value in (("--snapshot-times", args.snapshot_times), ("--slice-width", args.slice_width)):
            if value:
                raise SceneError(COMMAND_LINE, option, "sets the snapshots of a DEM run, and no --run is given: it "
                                 "would have no effect")
    if args.model_dashed and not (args.dem or args.model):
        raise SceneError(COMMAND_LINE, "--model-dashed", "is drawn in the y_com figure of --dem or --model, and "
                         "neither is given: it would have no effect")
    if sc is not None and sc.kind != "chute":
        raise SceneError(COMMAND_LINE, "--scene", f"{sc.name} is a {sc.kind} case: it has none of these figures "
                         "(profiles, y_com, v_avg, snapshots of a chute)")


def cmd_figures(args) -> int:
    from . import figures as fg

    sc = _scene(args)
    _refuse_idle_figure_options(args, sc)
    dem_dir = Path(args.dem) if args.dem else None
    species, diameters = _species(dem_dir, sc)
    out = Path(args.output)
    dem_ts, dem_prof = _read(dem_dir, "timeseries.csv"), _read(dem_dir, "profiles.csv")
    mod_ts, mod_prof = _read(args.model, "timeseries.csv"), _read(args.model, "profiles.csv")
    dashed = _read(args.model_dashed, "timeseries.csv")
    times = args.times or None
    written = []
    if dem_prof is not None or mod_prof is not None:
        written += fg.save(fg.profiles_figure(species, diameters, dem_prof, mod_prof, times), out / "profiles")
        written += fg.save(fg.phi_profiles_figure(dem_prof, mod_prof, times), out / "phi_profiles")
    if dem_ts is not None or mod_ts is not None:
        written += fg.save(fg.ycom_figure(species, diameters, dem_ts, mod_ts, dashed), out / "ycom")
        written += fg.save(fg.vavg_figure(dem_ts, mod_ts), out / "vavg")
    slices, grid = _read(dem_dir, "spanwise_profiles.csv"), _read(dem_dir, "spanwise_map.csv")
    span_times = times or (sorted(slices["t"].unique()) if slices is not None and not slices.empty else [])
    for t in span_times:
        if slices is not None and not slices.empty:
            written += fg.save(fg.spanwise_profiles_figure(species, diameters, slices, t), out / f"spanwise_profiles_t{t:g}")
        if grid is not None and not grid.empty:
            written += fg.save(fg.spanwise_map_figure(species, diameters, grid, t), out / f"spanwise_map_t{t:g}")
    if args.run:
        from analysis.dem.tables import RunInfo, frames_near

        info = RunInfo.read(args.run)
        type_colours = fg.run_type_colours(info)
        snap_t = args.snapshot_times or [0.0, None, None]
        if snap_t == [0.0, None, None]:
            last = dem_ts["t"].max() if dem_ts is not None else (sc.t_end if sc is not None else 0.0)
            snap_t = [0.0, 0.5 * last, last]
        frames = frames_near(args.run, snap_t)
        titles = [f"t = {info.time(f.timestep):g}" for f in frames]
        written += fg.save(fg.snapshots_figure(frames, titles, type_colours, info.base_surface_y), out / "snapshots_side")
        lz = frames[0].lengths[2]
        width = args.slice_width or lz / 5
        centres = [frames[0].box[2, 0] + lz * q for q in (0.3, 0.6, 0.9)]
        written += fg.save(fg.snapshots_figure([frames[len(frames) // 2]], [titles[len(frames) // 2]], type_colours,
                                               info.base_surface_y, view="slice", z_centres=centres, z_width=width),
                           out / "snapshots_slices")
    for p in written:
        print(p)
    return 0


def cmd_alpha_map(args) -> int:
    from . import figures as fg

    sc = _scene(args)
    if sc is None:
        raise SystemExit("alpha-map: --scene is required (sizes and model parameters)")
    names, diameters = list(sc.species_names), list(sc.diameters)
    if len(names) != 3:
        raise SystemExit(f"alpha-map: scene {sc.name} has {len(names)} species; the map is for ternaries")
    target = args.species or names[sorted(range(3), key=lambda i: diameters[i])[1]]
    phi = args.phi if args.phi is not None else sc.params["phi_max"]
    fig = fg.alpha_map_figure(diameters, phi, sc.params, names.index(target), name=target)
    for p in fg.save(fig, Path(args.output) / f"alpha_{target}_map"):
        print(p)
    return 0


def build_parser(parser_class=argparse.ArgumentParser) -> argparse.ArgumentParser:
    from scene.cli import positive_float, positive_int

    p = parser_class(prog="python -m analysis", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)

    def scene_args(q, variant=True):
        q.add_argument("--scene", help="scene file (sizes, species, sampling, profile times)")
        q.add_argument("--case", help="case of a multi-case scene file")
        if variant:
            q.add_argument("--variant", choices=["small", "paper"], help="DEM variant that ran")

    q = sub.add_parser("dem", help="DEM run directories (seeds of one case) -> timeseries.csv, profiles.csv")
    q.add_argument("runs", nargs="+", help="run directories (one per seed)")
    scene_args(q)
    q.add_argument("--bin-width", type=positive_float, help="override dem.sampling.bin_width (d_s)")
    q.add_argument("--window", type=positive_float, help="override dem.sampling.average_window")
    q.add_argument("--profile-times", type=float, nargs="+", help="override the scene's profile times")
    q.add_argument("--slices", type=positive_int, default=5, help="spanwise slices for slice profiles (default 5)")
    q.add_argument("--no-spanwise", action="store_true", help="skip spanwise fields")
    q.add_argument("--skip-damaged", action="store_true",
                   help="leave out runs that fail the checks (unfinished, frame gaps, lost atoms, another deck) "
                        "instead of refusing; they are named in dem_analysis.json (skipped_runs)")
    q.add_argument("-o", "--output", required=True)
    q.set_defaults(func=cmd_dem)

    q = sub.add_parser("compare", help="model vs DEM tables -> errors")
    q.add_argument("--model", required=True)
    q.add_argument("--dem", required=True)
    q.add_argument("--name", help="scene name in the summary (default: the DEM directory's name)")
    q.add_argument("-o", "--output", required=True)
    q.set_defaults(func=cmd_compare)

    q = sub.add_parser("summary", help="summary table over scenes from compare outputs")
    q.add_argument("dirs", nargs="+")
    q.add_argument("-o", "--output", required=True)
    q.set_defaults(func=cmd_summary)

    q = sub.add_parser("figures", help="the paper's figures from DEM and/or model tables")
    q.add_argument("--dem")
    q.add_argument("--model")
    q.add_argument("--model-dashed", help="a second model run drawn dashed (e.g. restarted from DEM)")
    q.add_argument("--run", help="a DEM run directory for snapshots")
    q.add_argument("--times", type=float, nargs="+", help="profile times to draw (default: all)")
    q.add_argument("--snapshot-times", type=float, nargs="+", help="default: 0, half, end")
    q.add_argument("--slice-width", type=positive_float, help="spanwise slice width of slice snapshots (default Lz/5)")
    scene_args(q)
    q.add_argument("-o", "--output", required=True)
    q.set_defaults(func=cmd_figures)

    q = sub.add_parser("alpha-map", help="map of alpha_M(f_L, f_S) with its zero contour (model only)")
    scene_args(q, variant=False)
    q.add_argument("--phi", type=positive_float, help="solids fraction (default: the parameter set's phi_max)")
    q.add_argument("--species", help="species whose alpha is mapped (default: the medium one)")
    q.add_argument("-o", "--output", required=True)
    q.set_defaults(func=cmd_alpha_map)
    return p


#: what each subcommand writes into its output folder (refused as folders there)
OUTPUTS = {
    "dem": ("timeseries.csv", "profiles.csv", "dem_analysis.json", "spanwise_profiles.csv", "spanwise_map.csv"),
    "compare": ("summary.csv", "errors.json", "profile_errors.csv"),
    "summary": ("summary.csv", "summary.md"),
    "figures": (),
    "alpha-map": (),
}


#: the kind of output folder each subcommand writes (scene.outputs: its manifest)
OUTPUT_KINDS = {"dem": "dem-analysis", "compare": "compare", "summary": "summary", "figures": "figures",
                "alpha-map": "alpha-map"}


def _inputs(args) -> list[Path]:
    """Files and folders a subcommand reads (its output folder must not be or hold them)."""
    found = [*(getattr(args, "runs", None) or []), *(getattr(args, "dirs", None) or [])]
    found += [getattr(args, key, None) for key in ("model", "dem", "model_dashed", "run", "scene")]
    return [Path(p) for p in found if p]


def _check_output(args) -> Path:
    from scene import check_output_dir

    return check_output_dir(args.output, OUTPUTS[args.command], kind=OUTPUT_KINDS[args.command],
                            inputs=_inputs(args))


def main(argv: Sequence[str] | None = None) -> int:
    from scene import SceneError, atomic_output_dir
    from scene.cli import ArgumentParser, guarded, refuse

    from .compare import CompareError
    from analysis.dem.tables import RunError
    from scene.dump import DumpError

    def body() -> int:
        args = build_parser(ArgumentParser).parse_args(argv)
        out = _check_output(args)
        report = io.StringIO()
        try:
            # the whole output folder appears at once, or not at all
            with atomic_output_dir(out, kind=OUTPUT_KINDS[args.command]) as tmp:
                args.output = str(tmp)
                try:
                    with contextlib.redirect_stdout(report):
                        rc = args.func(args)
                finally:
                    # what the subcommand printed, naming the folder its output ends up in
                    print(report.getvalue().replace(str(tmp), str(out)), end="")
            return rc
        except SystemExit as exc:
            if isinstance(exc.code, str):          # a subcommand's refusal
                return refuse(exc.code)
            raise

    return guarded(body, (SceneError, DumpError, RunError, CompareError))


if __name__ == "__main__":
    sys.exit(main())
