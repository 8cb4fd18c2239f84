"""Two-particle head-on collisions in LAMMPS, one per type pair, to check the restitution.

All pairs of a scene (flowing-flowing and flowing-base, the base particle frozen) collide
side by side in one LAMMPS run with the deck's own contact file (``in.contact``), without
gravity. Before contact the pair approaches at ``v0``; afterwards they separate at ``e v0``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from scene import Scene
from scene.dump import read_frame

from . import contact as ct
from .deck import STYLES, contact_text, write_data
from .layout import Layout
from .run import LammpsError, stream_lammps, lammps_command

#: gap between the surfaces before the collision, d_s
GAP = 0.2


def collision_deck(scene: Scene, workdir: str | Path, v0: float = 1.0) -> list[tuple[int, int]]:
    """Write ``in.collision`` (+ ``in.contact``, ``data.collision``) for every type pair of
    ``scene``; returns the pairs ``(i, j)`` in the order they are laid out along x."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    dem = scene.dem
    d = list(scene.diameters)
    d_b = float(dem["base_roughness"]["d"])
    law = ct.contact_law(dem["contact"])
    pairs = law.pairs(d, d_b)
    dt = law.time_step(pairs)
    n_types = len(d) + 1
    all_pairs = pairs
    diam = d + [d_b]
    spacing = 2 * max(diam) + 4 * GAP + 2.0
    width = 2 * max(diam) + 2.0
    types, dias, pos, vel = [], [], [], []
    # base-base never collides once the base is frozen (excluded from the neighbour lists)
    pairs = [p for p in pairs if not (p.i == n_types and p.j == n_types)]
    for k, p in enumerate(pairs):
        ra, rb = diam[p.i - 1] / 2, diam[p.j - 1] / 2
        xc = (k + 0.5) * spacing
        frozen = p.j == n_types
        types += [p.i, p.j]
        dias += [2 * ra, 2 * rb]
        pos += [[xc - GAP / 2 - ra, width / 2, width / 2], [xc + GAP / 2 + rb, width / 2, width / 2]]
        vel += [[v0 if frozen else v0 / 2, 0, 0], [0 if frozen else -v0 / 2, 0, 0]]
    layout = Layout(box=(len(pairs) * spacing, width, width), types=np.array(types), diameters=np.array(dias),
                    positions=np.array(pos), velocities=np.array(vel, dtype=float), counts=(), n_base_dropped=0,
                    lattice_top=0.0, lattice_bottom=0.0, base_cut=0.0, solid_volume_per_area=0.0)
    write_data(workdir / "data.collision", layout, n_types, title="head-on collisions")
    (workdir / "in.contact").write_text(contact_text(law, all_pairs, dt))
    n_run = int(np.ceil((GAP / v0 + 3 * max(p.collision_time for p in pairs)) / dt))
    flow_types = " ".join(str(t) for t in range(1, n_types))
    (workdir / "in.collision").write_text(f"""\
# Head-on collision of every type pair (types 1..{n_types - 1} flowing, {n_types} frozen base), no gravity.
{STYLES}
read_data       data.collision
pair_style      granular
include         in.contact
group           flow type {flow_types}
group           base type {n_types}
fix             freeze base freeze
fix             move flow nve/sphere
thermo          {n_run}
run             {n_run}
write_dump      all custom after.txt id type vx vy vz modify sort id
""")
    return [(p.i, p.j) for p in pairs]


def measure_restitution(scene: Scene, workdir: str | Path, lmp: str = "lmp", v0: float = 1.0) -> dict[str, float]:
    """Normal restitution of every type pair of ``scene`` measured in LAMMPS.

    Returns
    -------
    dict
        ``"i-j" -> e`` (LAMMPS types; the last type is the frozen base).
    """
    workdir = Path(workdir)
    pairs = collision_deck(scene, workdir, v0)
    with open(workdir / "collision.out", "w") as out:
        rc, error, _ = stream_lammps(lammps_command("in.collision", 1, lmp), workdir, out)
    if rc != 0:
        raise LammpsError(error or f"exit code {rc}", workdir, rc)
    frame = read_frame(workdir / "after.txt", ["vx"])
    vx = frame["vx"]
    return {f"{i}-{j}": float((vx[2 * k + 1] - vx[2 * k]) / v0) for k, (i, j) in enumerate(pairs)}
