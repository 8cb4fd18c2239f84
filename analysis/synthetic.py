"""Synthetic LAMMPS output for tests and benchmarks: dump frames and run directories.

Writes what ``lammps_inputs`` runs write (INTERFACES.md): ``dump custom`` text frames with
columns ``id type radius x y z vx vy vz`` (one space after every value, as LAMMPS does),
plain or gzipped, and a ``dem.json``.
"""

from __future__ import annotations

import gzip
import json
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np

COLUMNS = ("id", "type", "radius", "x", "y", "z", "vx", "vy", "vz")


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
              theta: float = 25.0, seed: int = 1, gz: bool = True, complete: bool = True) -> Path:
    """A run directory: ``dem.json`` and one dump file per frame ``dump/flow.<timestep>[.gz]``.

    ``species``: ``[{"name", "d", "type"}]``; ``frames``: ``(timestep, atoms)`` pairs.
    """
    run_dir = Path(run_dir)
    (run_dir / "dump").mkdir(parents=True, exist_ok=True)
    box = np.asarray(box, float)
    n_flow = n_base = 0
    for step, atoms in frames:
        name = f"flow.{step}" + (".gz" if gz else "")
        write_dump(run_dir / "dump" / name, [format_frame(step, box, atoms)])
        n_base = int(np.sum(np.asarray(atoms["type"]) == base_type))
        n_flow = len(atoms["type"]) - n_base
    meta = {"species": [dict(s) for s in species], "base_type": base_type, "base_surface_y": base_surface_y,
            "dt": dt, "tilt_step": tilt_step, "theta": theta, "box": list(box[:, 1] - box[:, 0]), "seed": seed,
            "n_atoms": {"flowing": n_flow, "base": n_base}, "complete": complete}
    (run_dir / "dem.json").write_text(json.dumps(meta, indent=2))
    return run_dir
