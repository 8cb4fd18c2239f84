"""Which DEM run directories may be analysed: the checks made before (and while) a run is binned.

The analysis trusts no run blindly (issue #13.3). A run is refused, with a
:class:`RunError` (a :class:`scene.SceneError`: one line naming the file, the field and the
reason), when

- ``dem.json`` lacks a field the analysis needs, or does not say ``complete: true``, or the
  end marker LAMMPS writes (``finished.txt``) is missing, or its log (``log.lammps``) reports
  an ERROR (:meth:`RunInfo.read`, :func:`check_complete`, :func:`check_log`);
- it was tilted before its layer settled: ``dem.json`` ``settle.settled`` false (mean kinetic
  energy per flowing sphere above ``dem.settle.ke_per_particle``), or a flowing sphere below the
  base surface (``settle.lowest_flowing_y`` under -0.24 d_s on a d_s base, lower on coarser ones:
  sunk into the base, :func:`sunk_into_base_limit`; decks since
  2026-12 stop before the tilt instead, :func:`check_settled`);
- its frame sequence has a gap or a duplicate: a missing or zero-byte dump, a plain and a
  gzipped dump of one step, a file whose name and frame disagree, a frame off the dump
  interval or beyond the last step (:func:`checked_dump_files`, :class:`FrameChecker`);
- a frame is impossible (:class:`FrameChecker`, per frame): a non-finite value, an atom id
  missing or repeated, atoms per type against ``dem.json``'s species counts and base count (a
  lost flowing atom), a radius other than its type's, a frozen base sphere that moved, a
  flowing sphere outside the periodic box or far above the bed;
- the seeds of one case come from different decks, or a deck from another scene than the
  one analysed (:func:`check_same_deck`, :func:`check_scene`).

Frames before the tilt (settling; the deck writes none) are left out, not checked.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from scene import SceneError
from scene.dump import DUMP_DIR, FINISHED_FILE, Frame, dump_files, dump_step

#: ``dem.json`` fields that define a deck apart from its seed: seeds of one case agree on all.
DECK_FIELDS = ("scene", "variant", "species", "base_type", "base_d", "dt", "tilt_step", "end_step", "t_end",
               "theta", "init", "box", "n_atoms.flowing", "solid_volume_per_area", "density", "contact.kn",
               "contact.kt_over_kn", "contact.friction", "contact.restitution", "contact.collision_steps",
               "dump.interval_steps", "dump.columns")


class RunError(SceneError):
    """A run directory that cannot be analysed; names the file, the field and the reason."""

    def __init__(self, origin: str | Path, field: str, reason: str):
        super().__init__(str(origin), field, reason)


def _field(raw: Mapping, dotted: str) -> Any:
    """``raw["a"]["b"]`` for ``"a.b"``; KeyError naming the dotted field when absent."""
    value: Any = raw
    for key in dotted.split("."):
        if not isinstance(value, Mapping) or key not in value:
            raise KeyError(dotted)
        value = value[key]
    return value


@dataclasses.dataclass(frozen=True)
class RunInfo:
    """What ``dem.json`` says about a run (lengths in d_s, time in sqrt(d_s/g))."""

    path: Path
    species: tuple[str, ...]
    diameters: tuple[float, ...]
    types: tuple[int, ...]
    counts: tuple[int, ...]          # flowing atoms per species
    base_type: int
    base_surface_y: float
    n_base: int
    dt: float
    tilt_step: int
    end_step: int
    dump_interval_steps: int
    theta: float
    box: tuple[float, ...]
    seed: int
    complete: bool
    raw: Mapping

    @property
    def meta_path(self) -> Path:
        return self.path / "dem.json"

    @classmethod
    def read(cls, run_dir: str | Path) -> "RunInfo":
        """Read ``dem.json``; :class:`RunError` naming the field when one is missing or garbled.

        An unfinished run (``complete`` false) reads: :func:`check_complete` refuses it.
        """
        run_dir = Path(run_dir)
        path = run_dir / "dem.json"
        try:
            with open(path) as fh:
                raw = json.load(fh)
        except OSError as exc:
            raise RunError(path, "dem.json", f"cannot read: {exc.strerror}") from None
        except json.JSONDecodeError as exc:
            raise RunError(path, "dem.json", f"not valid JSON ({exc})") from None
        if not isinstance(raw, dict):
            raise RunError(path, "dem.json", "not a JSON object")
        complete = raw.get("complete")
        if not isinstance(complete, bool):
            raise RunError(path, "complete", "missing (a run is analysed only when dem.json says complete: true)")
        field = "species"
        try:
            species = raw["species"]
            names = tuple(str(s["name"]) for s in species)
            diameters = tuple(float(s["d"]) for s in species)
            types = tuple(int(s["type"]) for s in species)
            counts = tuple(int(s["count"]) for s in species)
            values = {}
            for field, convert in (("base_type", int), ("base_surface_y", float), ("n_atoms.base", int),
                                   ("dt", float), ("tilt_step", int), ("end_step", int),
                                   ("dump.interval_steps", int), ("theta", float), ("seed", int)):
                value = _field(raw, field)
                # an unfinished run has no base surface or base count yet
                values[field] = None if (value is None and not complete) else convert(value)
            field = "box"
            box = tuple(float(v) for v in raw["box"])
        except KeyError as exc:
            raise RunError(path, exc.args[0] if field != "species" else f"species ({exc.args[0]})",
                           "missing") from None
        except (TypeError, ValueError) as exc:
            raise RunError(path, field, f"garbled ({exc})") from None
        if not names:
            raise RunError(path, "species", "empty")
        if len(set(types)) != len(types) or values["base_type"] in types:
            raise RunError(path, "species", f"atom types {list(types)} (base {values['base_type']}) are not distinct")
        if values["dt"] is not None and not values["dt"] > 0:
            raise RunError(path, "dt", f"{values['dt']} is not positive")
        if values["dump.interval_steps"] < 1:
            raise RunError(path, "dump.interval_steps", f"{values['dump.interval_steps']} is not positive")
        return cls(path=run_dir, species=names, diameters=diameters, types=types, counts=counts,
                   base_type=values["base_type"], base_surface_y=values["base_surface_y"],
                   n_base=values["n_atoms.base"], dt=values["dt"], tilt_step=values["tilt_step"],
                   end_step=values["end_step"], dump_interval_steps=values["dump.interval_steps"],
                   theta=values["theta"], box=box, seed=values["seed"], complete=complete, raw=raw)

    def time(self, timestep: int | np.ndarray) -> float | np.ndarray:
        """Time since the tilt of a frame."""
        return (np.asarray(timestep) - self.tilt_step) * self.dt

    def type_map(self, order: Sequence[str]) -> np.ndarray:
        """Lookup atom type -> species index in ``order``; the base -> -1, other types -> -2."""
        lut = np.full(max(*self.types, self.base_type) + 1, -2, np.int64)
        lut[self.base_type] = -1
        for name, t in zip(self.species, self.types):
            lut[t] = list(order).index(name)
        return lut

    def expected_steps(self) -> np.ndarray:
        """The timesteps the deck dumps: every interval from the tilt up to the last step."""
        return np.arange(self.tilt_step, self.end_step + 1, self.dump_interval_steps)


def check_complete(info: RunInfo) -> None:
    """Refuse a run whose ``dem.json`` does not say ``complete: true`` (with LAMMPS's error if
    any), or whose LAMMPS end marker (``finished.txt``) is missing or names another last step."""
    if not info.complete:
        error = info.raw.get("error")
        raise RunError(info.meta_path, "complete", "false: the run did not finish"
                       + (f" ({error})" if error else "") + "; rerun or resume it")
    marker = info.path / FINISHED_FILE
    try:
        words = marker.read_text().split()
        step = int(words[2])
    except OSError:
        raise RunError(marker, FINISHED_FILE, "missing: LAMMPS did not mark the run finished") from None
    except (IndexError, ValueError):
        raise RunError(marker, FINISHED_FILE, "garbled (expected 'finished step <N> time <t>')") from None
    if step != info.end_step:
        raise RunError(marker, "step", f"{step}, but the deck's last step is {info.end_step} (dem.json end_step)")
    check_log(info)
    check_settled(info)


#: the log the deck has LAMMPS write in a run directory (``log log.lammps append``)
LOG_FILE = "log.lammps"


def check_log(info: RunInfo) -> None:
    """Refuse a run whose LAMMPS log reports an ``ERROR``: it is damaged, whatever
    ``dem.json`` and the end marker say (a run without its log passes)."""
    log = info.path / LOG_FILE
    if not log.is_file():
        return
    with open(log, errors="replace") as fh:
        for number, line in enumerate(fh, 1):
            if line.startswith("ERROR"):
                raise RunError(log, f"line {number}", f"{line.strip()}: LAMMPS reported an error, so the run is "
                               f"damaged whatever dem.json and {FINISHED_FILE} say; rerun it")


#: a flowing sphere's centre this far (d_s) below where the smallest flowing sphere rests in a
#: square hollow of touching base spheres lies inside the base: for a d_s base that is 0.21
#: above the surface, so the limit is -0.24 (tern-2-snb before the new floor: -0.48); a unit
#: sphere rests 0.09 below the surface of 1.5-d base spheres and 0.5 below that of 2-d ones
SUNK_MARGIN = 0.45


def sunk_into_base_limit(base_d: float, d_min: float) -> float:
    """Lowest centre (relative to the base surface, d_s) a flowing sphere of diameter ``d_min``
    may have on a base of ``base_d`` spheres before it counts as inside the base."""
    # on the flowing spheres' floor (the deck's wall at the top layer's centre height) ...
    rest = (d_min - base_d) / 2.0
    square = ((base_d + d_min) / 2.0) ** 2 - base_d ** 2 / 2.0
    if square > 0.0:
        # ... or higher, on four base spheres (for base_d < 2 d_min); a sphere smaller than
        # (sqrt 2 - 1) base_d passes their hollow (tern-3-lnb: unit spheres on d = 3)
        rest = max(rest, math.sqrt(square) - base_d / 2.0)
    return rest - SUNK_MARGIN


def check_settled(info: RunInfo) -> None:
    """Refuse a run tilted before its layer settled (``dem.json`` ``settle``): not settled,
    or a flowing sphere sunk into the base. A run without the record (older decks) passes."""
    settle = info.raw.get("settle") or {}
    if "settled" in settle and not settle["settled"]:
        raise RunError(info.meta_path, "settle.settled",
                       f"false: {info.path.name} was tilted before its layer settled (mean kinetic energy per "
                       f"flowing sphere {settle.get('settle_ke_per_particle', float('nan')):.3g} m_s g d_s at the "
                       "tilt); rerun it with this deck generator")
    lowest = settle.get("lowest_flowing_y")
    limit = sunk_into_base_limit(float(info.raw.get("base_d", 1.0)), min(info.diameters))
    if lowest is not None and lowest < limit:
        raise RunError(info.meta_path, "settle.lowest_flowing_y",
                       f"{lowest:.3g}: a flowing sphere of {info.path.name} sank into the base (centre below "
                       f"the base surface by more than {-limit:.2g} d_s); rerun it with this deck generator")


def checked_dump_files(info: RunInfo) -> list[Path]:
    """The dump files from the tilt to the last step, in order, after checking the sequence.

    Raises
    ------
    RunError
        No dumps; a zero-byte dump; two files of one step (plain and gzipped); a step off the
        dump interval or beyond the last step; a missing step (a gap, or a run cut short).
    """
    dump_dir = info.path / DUMP_DIR
    files = [(s, p) for s, p in dump_files(info.path) if s >= info.tilt_step]
    if not files:
        raise RunError(dump_dir, "dump", "no dump files (dump/flow.<timestep>[.gz]) at or after the tilt")
    for (s0, p0), (s1, p1) in zip(files, files[1:]):
        if s0 == s1:
            raise RunError(p1, f"timestep {s1}", f"duplicate frame: {p0.name} holds the same step")
    for step, path in files:
        if path.stat().st_size == 0:
            raise RunError(path, f"timestep {step}", "empty file (0 bytes)")
        if (step - info.tilt_step) % info.dump_interval_steps or step > info.end_step:
            raise RunError(path, f"timestep {step}", f"not a dump step of the deck (every "
                           f"{info.dump_interval_steps} steps from {info.tilt_step} to {info.end_step}, dem.json)")
    have = np.array([s for s, _ in files])
    missing = np.setdiff1d(info.expected_steps(), have)
    if missing.size:
        s = int(missing[0])
        more = f" (and {missing.size - 1} more)" if missing.size > 1 else ""
        kind = "the run ends early" if s > have.max() else "a gap in the frame sequence"
        raise RunError(dump_dir, f"timestep {s}", f"dump missing{more}: {kind} (dumps every "
                       f"{info.dump_interval_steps} steps from {info.tilt_step} to {info.end_step}, dem.json)")
    return [p for _, p in files]


#: the per-atom columns :class:`FrameChecker` reads in every frame (a caller reads at least these)
FRAME_CHECK_COLUMNS = ("id", "type", "radius", "x", "y", "z", "vx", "vy", "vz")
#: distance (d_s) a frozen base sphere may lie from where it lay in the first frame checked:
#: the dump's six significant digits, not a motion
BASE_TOLERANCE = 1e-3
#: distance (d_s) a flowing sphere's centre may lie outside the periodic box in x and z, or
#: below its floor: LAMMPS wraps atoms into the box only when it rebuilds its neighbour lists
BOX_MARGIN = 1.0
#: a flowing sphere's centre lies at most this many deck heights (the initial box height Ly of
#: dem.json ``box``, the loose packing before settling) above the base surface: no chute flows or
#: bounces that high
ABOVE_BED_HEIGHTS = 3.0
#: relative tolerance of a radius against its type's d/2 (the dump's six significant digits)
RADIUS_RTOL = 1e-4


class FrameChecker:
    """Checks each frame of a run as it streams: the one owner of "an impossible frame".

    Per frame (read with at least :data:`FRAME_CHECK_COLUMNS`): one frame per file and the
    file's step; finite values; atom types of the deck, and its count per type; every atom id
    once, the same ids as the first frame checked; radii equal to their type's d/2; frozen
    base spheres where they lay in the first frame (within :data:`BASE_TOLERANCE`; a shear cell's
    top wall, which moves as one rigid slab, keeps its spheres' relative places), inside the
    base (below its surface by construction); flowing spheres inside the periodic box (within
    :data:`BOX_MARGIN`) and at most :data:`ABOVE_BED_HEIGHTS` deck heights above the base
    surface. A refusal (:class:`RunError`) names the file, the frame's time step, the atom and
    the check.
    """

    def __init__(self, info: RunInfo, files: Sequence[Path]):
        self.info = info
        self.pending = {str(p): p for p in files}
        n_types = max(*info.types, info.base_type) + 1
        self.want = np.zeros(n_types, np.int64)
        self.want[list(info.types)] = info.counts
        self.want[info.base_type] = info.n_base
        self.known = np.zeros(n_types, bool)
        self.known[[*info.types, info.base_type]] = True
        self.radius = np.zeros(n_types)
        for d, t in zip(info.diameters, info.types):
            self.radius[t] = 0.5 * d
        self.radius[info.base_type] = 0.5 * float(info.raw.get("base_d", 1.0))
        box = info.raw.get("box") or [math.nan] * 3
        self.lengths = (float(box[0]), float(box[2]))
        self.height_limit = info.base_surface_y + ABOVE_BED_HEIGHTS * float(box[1])
        # the first frame checked: its ids, its base spheres (by id) and their positions
        self.ids: np.ndarray | None = None
        self.base_ids: np.ndarray | None = None
        self.base_xyz: np.ndarray | None = None
        self.first_step: int | None = None
        # a shear cell's top wall (base type too) moves as one rigid slab: checked as rigid
        top = (info.raw.get("shear") or {}).get("top_ids")
        self.top_wall_ids = (int(top[0]), int(top[1])) if top else None

    def __call__(self, frame: Frame) -> None:
        """Raise :class:`RunError` naming the frame's file, time step and atom when the frame is
        not one the deck can have written."""
        path = self.pending.pop(frame.source, None)
        if path is None or frame.index != 0:
            raise RunError(frame.source, f"frame {frame.index} (timestep {frame.timestep})",
                           "a second frame in one file (the deck writes one frame per file)")
        if dump_step(path) != frame.timestep:
            raise RunError(path, "TIMESTEP", f"{frame.timestep} but the file name says {dump_step(path)}")
        step, info = frame.timestep, self.info

        def refuse(atom, check: str, reason: str):
            raise RunError(path, f"timestep {step}, atom {atom}", f"{check}: {reason}")

        data = np.column_stack([frame[c] for c in FRAME_CHECK_COLUMNS])
        bad = ~np.isfinite(data)
        if bad.any():
            row, col = (int(k) for k in np.argwhere(bad)[0])
            atom = int(data[row, 0]) if np.isfinite(data[row, 0]) else f"in row {row + 1}"
            refuse(atom, "finite values", f"{FRAME_CHECK_COLUMNS[col]} = {data[row, col]} "
                   f"({int(bad.any(axis=1).sum())} atom(s) with a non-finite value): a damaged frame")
        ids_raw, typ_raw = frame["id"], frame["type"]
        typ = typ_raw.astype(np.int64)
        unknown = (typ != typ_raw) | (typ < 0) | (typ >= self.want.size)
        unknown[~unknown] = ~self.known[typ[~unknown]]
        if unknown.any():
            k = int(np.flatnonzero(unknown)[0])
            types = sorted({int(t) if t == int(t) else float(t) for t in typ_raw[unknown]})
            raise RunError(path, f"timestep {step}, atom {int(ids_raw[k])}",
                           f"atom types {types} are neither a species nor the base in {info.meta_path}")
        have = np.bincount(typ, minlength=self.want.size)
        if not np.array_equal(have, self.want):
            t = int(np.flatnonzero(have != self.want)[0])
            what = "base" if t == info.base_type else f"species {info.species[info.types.index(t)]}"
            raise RunError(path, f"timestep {step}, atoms of type {t}", f"{have[t]} in the frame, {self.want[t]} in "
                           f"the deck ({what}, {info.meta_path}): the atom set differs from the deck's")
        ids = ids_raw.astype(np.int64)
        if np.any(ids != ids_raw) or np.any(ids < 1):
            k = int(np.flatnonzero((ids != ids_raw) | (ids < 1))[0])
            refuse(ids_raw[k], "atom ids", "not a positive whole number: a damaged frame")
        order = np.argsort(ids, kind="stable")
        sorted_ids = ids[order]
        repeated = np.flatnonzero(sorted_ids[1:] == sorted_ids[:-1])
        if repeated.size:
            atom = int(sorted_ids[repeated[0]])
            refuse(atom, "every atom id once", f"id {atom} appears {int(np.sum(ids == atom))} times in the frame")
        if self.ids is None:
            self.ids, self.first_step = sorted_ids, step
        elif not np.array_equal(sorted_ids, self.ids):
            lost = np.setdiff1d(self.ids, sorted_ids)
            atom = int(lost[0]) if lost.size else int(np.setdiff1d(sorted_ids, self.ids)[0])
            refuse(atom, "every atom id once", ("missing" if lost.size else "new") + " in this frame, against the "
                   f"frame at timestep {self.first_step}: another atom took its place")
        radius = frame["radius"]
        off = np.abs(radius - self.radius[typ]) > RADIUS_RTOL * self.radius[typ]
        if off.any():
            k = int(np.flatnonzero(off)[0])
            what = "the base" if typ[k] == info.base_type else f"species {info.species[info.types.index(typ[k])]}"
            refuse(int(ids[k]), "radius", f"{radius[k]:g}, but type {typ[k]} ({what}) has radius "
                   f"{self.radius[typ[k]]:g} (dem.json): a damaged frame")
        self._check_positions(frame, ids, typ, refuse)

    def _check_positions(self, frame: Frame, ids: np.ndarray, typ: np.ndarray, refuse) -> None:
        """Frozen base spheres where they lay; flowing spheres inside the box and near the bed."""
        info = self.info
        xyz = np.column_stack([frame["x"], frame["y"], frame["z"]])
        for axis, name in ((0, "x"), (2, "z")):
            length = self.lengths[0 if axis == 0 else 1]
            if abs(frame.lengths[axis] - length) > 1e-6 * max(1.0, length):
                raise RunError(frame.source, f"timestep {frame.timestep}, box",
                               f"{name} length {frame.lengths[axis]:g}, the deck's {length:g} (dem.json box): "
                               "not this run's frame")
        base = typ == info.base_type
        order = np.argsort(ids[base], kind="stable")
        base_ids, base_xyz = ids[base][order], xyz[base][order]
        on_top_wall = (np.zeros(base_ids.size, bool) if self.top_wall_ids is None else
                       (base_ids >= self.top_wall_ids[0]) & (base_ids <= self.top_wall_ids[1]))
        if self.base_xyz is None:
            top = float(info.raw.get("base_d", 1.0)) * 0.5 + info.base_surface_y
            high = np.flatnonzero((base_xyz[:, 1] > top + BASE_TOLERANCE) & ~on_top_wall)
            if high.size:
                k = int(high[0])
                refuse(int(base_ids[k]), "frozen base", f"y = {base_xyz[k, 1]:g}, above the base (surface "
                       f"{info.base_surface_y:g} + half a base diameter): a damaged frame")
            self.base_ids, self.base_xyz = base_ids, base_xyz
        else:
            shift = base_xyz - self.base_xyz
            if on_top_wall.any():
                # the top wall's spheres all move by the wall's displacement (x modulo the box)
                wall = shift[on_top_wall]
                wall[:, 0] -= self.lengths[0] * np.round((wall[:, 0] - wall[0, 0]) / self.lengths[0])
                shift[on_top_wall] = wall - np.median(wall, axis=0)
            moved = np.linalg.norm(shift, axis=1)
            far = np.flatnonzero(moved > BASE_TOLERANCE)
            if far.size:
                k = int(far[np.argmax(moved[far])])
                refuse(int(base_ids[k]), "frozen base", f"moved {moved[k]:.3g} d_s from where it lay at timestep "
                       f"{self.first_step} ({np.array2string(self.base_xyz[k], precision=4, separator=', ')} -> "
                       f"{np.array2string(base_xyz[k], precision=4, separator=', ')}): a damaged frame")
        flowing = ~base
        fx = xyz[flowing]
        lo, hi = frame.box[:, 0], frame.box[:, 1]
        for axis, name in ((0, "x"), (2, "z")):
            out = np.flatnonzero((fx[:, axis] < lo[axis] - BOX_MARGIN) | (fx[:, axis] > hi[axis] + BOX_MARGIN))
            if out.size:
                k = int(out[0])
                refuse(int(ids[flowing][k]), "inside the periodic box", f"{name} = {fx[k, axis]:g} outside "
                       f"[{lo[axis]:g}, {hi[axis]:g}] by more than {BOX_MARGIN:g} d_s: a damaged frame")
        below = np.flatnonzero(fx[:, 1] < lo[1] - BOX_MARGIN)
        if below.size:
            k = int(below[0])
            refuse(int(ids[flowing][k]), "inside the periodic box", f"y = {fx[k, 1]:g} below the floor of the box "
                   f"({lo[1]:g}): a damaged frame")
        above = np.flatnonzero(fx[:, 1] > self.height_limit)
        if above.size:
            k = int(above[np.argmax(fx[above, 1])])
            refuse(int(ids[flowing][k]), "above the bed", f"y = {fx[k, 1]:g}, {fx[k, 1] - info.base_surface_y:.4g} "
                   f"d_s above the base surface, more than {ABOVE_BED_HEIGHTS:g} deck heights "
                   f"({self.height_limit - info.base_surface_y:.4g} d_s, dem.json box): a damaged frame")

    def finish(self) -> None:
        """Refuse files that gave no frame (a dump holding only whitespace)."""
        if self.pending:
            raise RunError(next(iter(self.pending)), "dump", "holds no frame")


def deck_facts(info: RunInfo) -> dict[str, Any]:
    """The :data:`DECK_FIELDS` of a run (None where absent), for comparing seeds."""
    out = {}
    for name in DECK_FIELDS:
        try:
            out[name] = _field(info.raw, name)
        except KeyError:
            out[name] = None
    if out["box"] is not None:
        # the base (Lx, Lz) is the deck's; the initial height Ly is where a seed's packing ends
        out["box"] = [out["box"][0], out["box"][2]]
    return out


def check_same_deck(reference: RunInfo, other: RunInfo) -> None:
    """Refuse ``other`` as a seed of ``reference``'s case when their decks differ (or the seed repeats)."""
    a, b = deck_facts(reference), deck_facts(other)
    for name in DECK_FIELDS:
        if a[name] != b[name]:
            raise RunError(other.meta_path, name, f"{b[name]!r} but {a[name]!r} in {reference.meta_path}: "
                           "not seeds of one deck")
    if other.seed == reference.seed:
        raise RunError(other.meta_path, "seed", f"{other.seed} is also the seed of {reference.path} "
                       "(the same run given twice?)")


@dataclasses.dataclass(frozen=True)
class ExpectedDeck:
    """What the analysed scene says a run's deck must hold (compared with ``dem.json``)."""

    scene: str
    variant: str | None                              # the DEM variant the scene was taken at
    species: tuple[tuple[str, float, float], ...]    # (name, d, fraction)
    theta: float                                     # degrees
    t_end: float
    base: tuple[float, float]                        # Lx, Lz of the base (d_s)
    contact: Mapping[str, float]
    dump_interval: float

    @classmethod
    def from_scene(cls, scene) -> "ExpectedDeck":
        dem = scene.dem
        return cls(scene=scene.name, variant=scene.variant, species=tuple((s.name, s.d, s.fraction) for s in scene.species),
                   theta=scene.theta_deg, t_end=scene.t_end, base=tuple(float(v) for v in dem["base"]),
                   contact=dict(dem["contact"]), dump_interval=float(dem["sampling"]["dump_interval"]))


def check_scene(info: RunInfo, expected: ExpectedDeck) -> None:
    """Refuse a run whose deck was not built from the scene analysed (names the first difference)."""
    raw = info.raw

    def differs(field: str, have: Any, want: Any) -> None:
        ok = (math.isclose(float(have), float(want), rel_tol=1e-9, abs_tol=1e-12)
              if isinstance(want, float) and isinstance(have, (int, float)) else have == want)
        if not ok:
            raise RunError(info.meta_path, field, f"{have!r} but {want!r} in the scene ({expected.scene}): "
                           "the run's deck is not this scene's")

    differs("scene", raw.get("scene"), expected.scene)
    if raw.get("variant") != expected.variant:
        raise RunError(info.meta_path, "variant", f"{raw.get('variant')!r} but the scene ({expected.scene}) is "
                       f"taken at {expected.variant!r}: give the variant that ran (--variant)")
    run_species = [(s.get("name"), s.get("d"), s.get("fraction")) for s in raw["species"]]
    if sorted(n for n, _, _ in run_species) != sorted(n for n, _, _ in expected.species):
        differs("species", [n for n, _, _ in run_species], [n for n, _, _ in expected.species])
    for name, d, fraction in expected.species:
        _, d_run, f_run = next(s for s in run_species if s[0] == name)
        differs(f"species.{name}.d", d_run, float(d))
        differs(f"species.{name}.fraction", f_run, float(fraction))
    differs("theta", raw.get("theta"), float(expected.theta))
    differs("t_end", raw.get("t_end"), float(expected.t_end))
    box = list(raw.get("box") or [math.nan] * 3)
    differs("box", [box[0], box[2]], list(expected.base))
    for key, value in expected.contact.items():
        differs(f"contact.{key}", (raw.get("contact") or {}).get(key), float(value))
    interval = info.dump_interval_steps * info.dt
    if abs(interval - expected.dump_interval) > 0.5 * info.dt:
        differs("dump.interval_steps", f"{info.dump_interval_steps} steps = {interval:g}",
                f"dem.sampling.dump_interval {expected.dump_interval:g}")
