"""Read the particle frames a deck writes (``dump/flow.<step>[.gz]``, LAMMPS ``dump custom``).

A minimal reader for tests and benchmarks; the analysis package reads the same files.
"""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np

from .deck import DUMP_DIR

FRAME_RE = re.compile(r"flow\.(\d+)(\.gz)?$")


def dump_files(workdir: str | Path) -> list[tuple[int, Path]]:
    """Frames of a run directory as ``(step, path)``, by step."""
    frames = []
    for p in (Path(workdir) / DUMP_DIR).glob("flow.*"):
        m = FRAME_RE.search(p.name)
        if m:
            frames.append((int(m.group(1)), p))
    return sorted(frames)


def read_dump(path: str | Path) -> dict[str, np.ndarray | int]:
    """One frame: ``step`` (int), ``box`` ((3, 2) bounds) and one array per column."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as fh:
        lines = fh.read().splitlines()
    step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    ib = next(i for i, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    box = np.array([[float(v) for v in lines[ib + k].split()[:2]] for k in (1, 2, 3)])
    ia = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    columns = lines[ia].split()[2:]
    data = np.loadtxt(lines[ia + 1: ia + 1 + n], ndmin=2) if n else np.zeros((0, len(columns)))
    frame: dict[str, np.ndarray | int] = {"step": step, "box": box}
    for k, name in enumerate(columns):
        col = data[:, k]
        frame[name] = col.astype(int) if name in ("id", "type") else col
    return frame
