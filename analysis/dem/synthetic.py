"""Synthetic LAMMPS output for tests and benchmarks: dump frames and run directories.

Writes what ``lammps_inputs`` runs write (docs/INTERFACES.md): ``dump custom`` text frames with
the deck's columns (:data:`scene.dump.DUMP_COLUMNS`; one space after every value, as LAMMPS
does), plain or gzipped, named as the deck names them, a ``dem.json`` and (complete runs) the end marker.
"""

from __future__ import annotations

import gzip
import json
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np

from scene.dump import DUMP_COLUMNS as COLUMNS
from scene.dump import DUMP_DIR, DUMP_STEM, FINISHED_FILE
from scene.solids import sphere_volume


def format_frame(timestep: int, box: np.ndarray, atoms: Mapping[str, np.ndarray],
                 boundary: str = "pp ff pp", float_format: str = "%g") -> str:
    """One frame as LAMMPS writes it. ``atoms`` maps the columns of :data:`COLUMNS` to arrays
    (``id`` defaults to 1..n, velocities to 0)."""
    n = len(atoms["y"])
    cols = []
    for c in COLUMNS:
        v = atoms.get(c)
        if v is None:
            v = np.arange(1, n + 1) if c == "id" else np.zeros(n)
        cols.append(np.asarray(v))
    body = []
    fmt = " ".join(["%d", "%d"] + [float_format] * (len(COLUMNS) - 2)) + " "
    table = np.column_stack([c.astype(float) for c in cols])
    lines = "\n".join(fmt % tuple(row) for row in table.tolist())
    head = (f"ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS {boundary}\n"
            + "".join(f"{lo:.16g} {hi:.16g}\n" for lo, hi in np.asarray(box)) + "ITEM: ATOMS " + " ".join(COLUMNS) + "\n")
    body.append(head)
    if n:
        body.append(lines + "\n")
    return "".join(body)


def write_dump(path: str | Path, frames: Iterable[str], compress: bool | None = None) -> Path:
    """Write formatted frames to ``path`` (gzipped if it ends with ``.gz`` or ``compress``)."""
    path = Path(path)
    compress = path.suffix == ".gz" if compress is None else compress
    text = "".join(frames).encode()
    if compress:
        with gzip.open(path, "wb", compresslevel=6) as fh:
            fh.write(text)
    else:
        path.write_bytes(text)
    return path


def simple_cubic(lx: float, ly: float, lz: float, spacing: float = 1.0, y0: float = 0.0) -> np.ndarray:
    """Centres of a simple cubic lattice filling ``[0,lx) x [y0, y0+ly) x [0,lz)``, shape (n, 3)."""
    xs = (np.arange(int(round(lx / spacing))) + 0.5) * spacing
    ys = y0 + (np.arange(int(round(ly / spacing))) + 0.5) * spacing
    zs = (np.arange(int(round(lz / spacing))) + 0.5) * spacing
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


def write_run(run_dir: str | Path, species: Sequence[Mapping], frames: Iterable[tuple[int, Mapping[str, np.ndarray]]],
              box: np.ndarray, base_type: int, base_surface_y: float = 0.0, dt: float = 1e-4, tilt_step: int = 0,
              theta: float = 25.0, seed: int = 1, gz: bool = True, complete: bool = True,
              scene: Mapping | None = None) -> Path:
    """A run directory: ``dem.json`` and one dump file per frame ``dump/flow.<timestep>[.gz]``.

    ``species``: ``[{"name", "d", "type"}]`` (``fraction`` and ``count`` are taken from the
    first frame after the tilt unless given); ``frames``: ``(timestep, atoms)`` pairs. The
    dump interval and last step in ``dem.json`` are those of the frames after the tilt.
    ``scene``: further ``dem.json`` fields (e.g. ``scene``, ``t_end``, ``contact``) to match a
    scene the run is analysed with.
    """
    run_dir = Path(run_dir)
    (run_dir / DUMP_DIR).mkdir(parents=True, exist_ok=True)
    box = np.asarray(box, float)
    steps, first = [], None
    for step, atoms in frames:
        name = f"{DUMP_STEM}.{step}" + (".gz" if gz else "")
        write_dump(run_dir / DUMP_DIR / name, [format_frame(step, box, atoms)])
        if step >= tilt_step:
            steps.append(step)
            first = atoms if first is None else first
    typ = np.asarray(first["type"]) if first is not None else np.zeros(0, int)
    radius = np.asarray(first.get("radius", np.full(typ.size, 0.5))) if first is not None else np.zeros(0)
    volume = {int(t): float(np.sum(sphere_volume(2.0 * radius[typ == t]))) for t in set(typ.tolist())}
    flowing = sum(v for t, v in volume.items() if t != base_type) or 1.0
    listed = []
    for s in species:
        entry = dict(s)
        entry.setdefault("count", int(np.sum(typ == entry["type"])))
        entry.setdefault("fraction", volume.get(int(entry["type"]), 0.0) / flowing)
        listed.append(entry)
    steps = sorted(steps)
    interval = int(np.diff(steps).min()) if len(steps) > 1 else 1
    end_step = steps[-1] if steps else tilt_step
    meta = {"species": listed, "base_type": base_type, "base_surface_y": base_surface_y,
            "dt": dt, "tilt_step": tilt_step, "end_step": end_step, "t_end": (end_step - tilt_step) * dt,
            "theta": theta, "box": list(box[:, 1] - box[:, 0]), "seed": seed,
            "n_atoms": {"flowing": int(np.sum(typ != base_type)), "base": int(np.sum(typ == base_type))},
            "dump": {"interval_steps": interval, "columns": list(COLUMNS)}, "complete": complete,
            **dict(scene or {})}
    (run_dir / "dem.json").write_text(json.dumps(meta, indent=2))
    if complete:
        (run_dir / FINISHED_FILE).write_text(f"finished step {end_step} time {(end_step - tilt_step) * dt:g}\n")
    return run_dir


def deck_fields(scene) -> dict:
    """The ``dem.json`` fields a deck of ``scene`` (a :class:`scene.Scene` at its variant)
    records about the scene, for ``write_run(..., scene=deck_fields(sc))``."""
    return {"scene": scene.name, "variant": scene.variant, "theta": scene.theta_deg, "t_end": scene.t_end,
            "init": scene.init, "contact": dict(scene.dem["contact"])}
