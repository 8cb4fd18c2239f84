"""How many particles, where they start, and the checks made before LAMMPS is started.

Particle-count rule
-------------------
The flowing solid volume per unit base area is ``depth * phi_max`` (``phi_max`` of the
scene's parameter set), i.e. the layer would be ``depth`` deep at rest at ``phi_max``. The
total solid volume ``V`` is shared out by the scene's volume fractions:
``N_i = round(f_i V' / v_i)`` with ``v_i = pi d_i^3 / 6`` and ``V' = sum_j N_j v_j`` the
volume actually placed, iterated to a fixed point, so that every species' volume fraction
among the flowing solids is within half a particle of the scene's (one particle at worst).
The continuum computes its ``h_min`` from the DEM's actual flowing volume downstream.

Initial state
-------------
Base particles (type N+1) start at random, without overlaps, in a loose slab (solids fraction
0.15) just above a flat wall at y = 0 (a lattice would settle into a regular square layer);
they are dropped, settled, trimmed to ``base_roughness.layers`` base diameters and frozen in
the deck. The flowing spheres start above them on a compact cubic lattice without contacts
(also across the periodic x and z boundaries): cells of edge ``LATTICE_GAP`` largest diameters,
each holding one packet, a ``kx x ky x kz`` sub-lattice of one species with ``k`` the
largest whole number of its spheres (plus the 5 % gap) that fits along each cell edge (1 for
the largest species; 8 small spheres per cell in a 2:1 mixture). Packets fill the cells
layer by layer from the bottom: shuffled (``mixed``), smallest first (``snb``) or largest first
(``lnb``). Compared with one sphere per cell (before 2026-12) the lattice of a small-rich
mixture is lower (tern-3-lnb small: the lattice top 113 d_s above the base, spheres fell from
~160 before), so the spheres fall less far. The deck
lowers the lattice onto the frozen base before the flowing spheres move (``lattice_bottom``).
"""

from __future__ import annotations

import dataclasses
import math
import os
from typing import Sequence

import numpy as np

from scene import Scene, SceneError, check_dem_run, resolve_mapping
from scene.solids import solid_depth_at_rest, sphere_volume
from scene.defaults import schema_default

#: lattice spacing of the flowing spheres in largest diameters (gap of 5 %)
LATTICE_GAP = 1.05
#: solids fraction of the loose random slab the base particles drop from
BASE_SLAB_FRACTION = 0.15
#: base particles dropped, in dense monolayers (1.1547 / d_b^2 per unit area each);
#: about two layers' worth settles to a full first layer plus some on top, which is cut away
BASE_MONOLAYERS = 2.0
#: fewest particles of a species present in the scene
MIN_PER_SPECIES = 10
#: random initial velocity amplitude of the flowing lattice, sqrt(g d_s) (breaks symmetry)
LATTICE_VELOCITY = 0.05


@dataclasses.dataclass(frozen=True)
class Layout:
    """Positions and types of every atom of the initial state."""

    box: tuple[float, float, float]            # Lx, Ly (initial height), Lz
    types: np.ndarray                          # (n,) LAMMPS types; base = N+1
    diameters: np.ndarray                      # (n,)
    positions: np.ndarray                      # (n, 3)
    velocities: np.ndarray                     # (n, 3)
    counts: tuple[int, ...]                    # flowing particles per species
    n_base_dropped: int
    lattice_top: float                         # highest flowing lattice centre
    lattice_bottom: float                      # bottom face of the lowest lattice cells
    base_cut: float                            # base centres above this are deleted
    solid_volume_per_area: float               # flowing solids / base area (target)


def particle_counts(fractions: Sequence[float], diameters: Sequence[float], volume: float) -> list[int]:
    """Particles per species for a flowing solid volume ``volume`` (d_s^3).

    Iterates ``N_i = round(f_i V' / v_i)``, ``V' = sum N_j v_j`` to a fixed point (see the
    module docstring), so the placed fractions are within half a particle of ``fractions``.
    """
    f = np.asarray(fractions, dtype=float)
    v = sphere_volume(diameters)
    target = volume
    counts = np.rint(f * target / v).astype(int)
    for _ in range(50):
        placed = float(counts @ v)
        new = np.rint(f * placed / v).astype(int)
        if np.array_equal(new, counts):
            break
        counts = new
    return [int(c) for c in counts]


def flowing_counts(scene: Scene) -> list[int]:
    """Flowing particles per species of a DEM scene: solid volume ``depth * phi_max`` per base area."""
    lx, lz = (float(w) for w in scene.dem["base"])
    volume = solid_depth_at_rest(scene.depth, scene.params["phi_max"]) * lx * lz
    return particle_counts(scene.fractions, scene.diameters, volume)


def auto_ranks(n_atoms: int) -> int:
    """MPI ranks for ``dem.mpi_ranks = 0``: one below 5000 atoms (communication eats the gain,
    docs/dem.md), else up to two (the cores of the developers' machine)."""
    return 1 if n_atoms < 5000 else max(1, min(2, os.cpu_count() or 1))


def planned_ranks(scene: Scene) -> int:
    """MPI ranks a scene's run will use: ``dem.mpi_ranks``, or by its size (:func:`auto_ranks`)."""
    return int(scene.dem["mpi_ranks"]) or auto_ranks(sum(flowing_counts(scene)))


def check_scene(scene: Scene) -> None:
    """Every check that must pass before a deck is written; raises :class:`scene.SceneError`.

    The scene package owns the scene's checks (species, angle, contact, sampling, box and
    depth); a scene altered after loading goes through them again here (it is resolved anew,
    :func:`scene.resolve_mapping` of its :meth:`~scene.Scene.to_dict`, and its variant's DEM
    timing checked, :func:`scene.check_dem_run`). This adds what only a deck knows: the start
    (mixed, snb or lnb), the intervals against the time step, particle counts.
    """
    origin = scene.origin
    if not scene.has_dem:
        raise SceneError(origin, "dem", "this is a model-only scene (no dem section); add `dem: {}`")
    if isinstance(scene.init, dict) or scene.init not in ("mixed", "snb", "lnb"):
        raise SceneError(origin, "init", f"the DEM starts from mixed, snb or lnb, not {scene.init!r}")
    check_dem_run(resolve_mapping(scene.to_dict(), origin))
    d, f = scene.diameters, scene.fractions
    dem = scene.dem
    lx, lz = (float(w) for w in dem["base"])
    contact, rough, sampling = dem["contact"], dem["base_roughness"], dem["sampling"]
    # every interval a whole number of time steps at least (a shorter one would round to 0 steps)
    from . import contact as ct

    pairs = ct.pair_table(d, float(rough["d"]), contact)
    dt = ct.time_step(pairs, contact["collision_steps"])
    collision = min(p.collision_time for p in pairs)
    for key in ("dump_interval", "restart_interval", "thermo_interval"):
        if sampling[key] < dt:
            # an interval no shorter than one collision of the default contact is a sensible one: then
            # the stiffness made the step long (a soft contact), and the refusal names it
            default_kn = float(schema_default("dem.contact.kn"))
            default_collision = min(p.collision_time for p in ct.pair_table(d, float(rough["d"]),
                                                                            {**contact, "kn": default_kn}))
            if sampling[key] >= default_collision:
                raise SceneError(origin, "dem.contact.kn",
                                 f"{contact['kn']:g} sets the shortest collision time {collision:.4g} and the time "
                                 f"step {dt:.4g} (/ dem.contact.collision_steps), longer than dem.sampling.{key} = "
                                 f"{sampling[key]:g}: the contact is too soft (default {default_kn:g})")
            raise SceneError(origin, f"dem.sampling.{key}",
                             f"{sampling[key]:g} is shorter than the time step {dt:.4g} (shortest collision "
                             f"time {collision:.4g} of dem.contact.kn = {contact['kn']:g}, / "
                             f"dem.contact.collision_steps)")
    volume = solid_depth_at_rest(scene.depth, scene.params["phi_max"]) * lx * lz
    counts = particle_counts(f, d, volume)
    for s, n in zip(scene.species, counts):
        if s.fraction > 0 and n < MIN_PER_SPECIES:
            raise SceneError(origin, "depth",
                             f"too few particles for the requested depth: depth {scene.depth} on a "
                             f"{lx:g} x {lz:g} base gives {n} of species '{s.name}' (need >= "
                             f"{MIN_PER_SPECIES}); make the layer deeper or the base wider")


def random_loose_packing(n: int, d: float, base: tuple[float, float], fraction: float,
                         rng: np.random.Generator) -> np.ndarray:
    """``n`` non-overlapping spheres of diameter ``d`` placed at random (sequential insertion)
    in a slab over a periodic ``base = (Lx, Lz)``, filled to solids ``fraction``; (n, 3)."""
    lx, lz = base
    height = n * sphere_volume(d) / (fraction * lx * lz)
    lo, hi = 0.5 * d + 0.05 * d, 0.5 * d + 0.05 * d + height
    pos = np.empty((n, 3))
    k = 0
    while k < n:
        trial = np.array([rng.uniform(0, lx), rng.uniform(lo, hi), rng.uniform(0, lz)])
        delta = pos[:k] - trial
        delta[:, 0] -= lx * np.round(delta[:, 0] / lx)
        delta[:, 2] -= lz * np.round(delta[:, 2] / lz)
        if k == 0 or np.min(np.einsum("ij,ij->i", delta, delta)) > (1.02 * d) ** 2:
            pos[k] = trial
            k += 1
    return pos


def packet_sizes(diameters: Sequence[float], cell: Sequence[float]) -> np.ndarray:
    """Spheres along each cell edge (x, y, z) of each species, (n_species, 3): the most that
    fit with the lattice gap, at least 1."""
    d = np.asarray(diameters, dtype=float)[:, None]
    return np.maximum(1, np.floor(np.asarray(cell, dtype=float)[None, :] / (LATTICE_GAP * d) + 1e-9)).astype(int)


def packet_lattice(counts: Sequence[int], diameters: Sequence[float], cells: tuple[int, int],
                   cell: Sequence[float], bottom: float, init: str,
                   rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Species (0-based) and centres of the flowing spheres on the compact packet lattice.

    Parameters
    ----------
    counts : sequence of int
        Spheres per species.
    diameters : sequence of float
        Diameter per species; the cell edge ``cell`` is at least ``LATTICE_GAP`` times the largest.
    cells : (nx, nz)
        Cells per layer along x and z (the periodic box is ``nx cell[0]`` by ``nz cell[2]``).
    cell : (sx, sy, sz)
        Cell edges.
    bottom : float
        Height of the bottom face of the lowest layer of cells.
    init : {"mixed", "snb", "lnb"}
        Order of the packets from the bottom: shuffled, smallest first, largest first.
    rng : numpy.random.Generator

    Returns
    -------
    species : (n,) int
    positions : (n, 3) float
        No two spheres touch: each lies inside its packet's sub-cell of edge >= ``LATTICE_GAP`` d.
    """
    d = np.asarray(diameters, dtype=float)
    sx, sy, sz = (float(c) for c in cell)
    nx, nz = cells
    k = packet_sizes(d, cell)
    size = k.prod(axis=1)
    # packets: (species, spheres in it); the last packet of a species may be partly filled
    packets = [(i, min(size[i], n - j)) for i, n in enumerate(counts) for j in range(0, n, size[i])]
    order = np.arange(len(packets))
    if init == "mixed":
        order = rng.permutation(len(packets))
    else:
        # stable sort by diameter: snb puts the smallest at the bottom, lnb the largest
        key = np.array([d[i] for i, _ in packets]) * (1.0 if init == "snb" else -1.0)
        order = np.argsort(key, kind="stable")
    per_layer = nx * nz
    species, positions = [], []
    for c, idx in enumerate(order):
        i, n = packets[idx]
        layer = c // per_layer
        if c % per_layer == 0:
            # the cells of each layer in random order, so a partly filled layer is filled at random
            in_layer = rng.permutation(per_layer)
        site = in_layer[c % per_layer]
        origin = np.array([(site % nx) * sx, bottom + layer * sy, (site // nx) * sz])
        kx, ky, kz = k[i]
        sub = rng.permutation(size[i])[:n]
        ijk = np.column_stack([sub % kx, (sub // kx) % ky, sub // (kx * ky)])
        positions.append(origin + (ijk + 0.5) * np.array([sx, sy, sz]) / k[i])
        species.append(np.full(n, i))
    return np.concatenate(species), np.vstack(positions)


def build_layout(scene: Scene, seed: int) -> Layout:
    """Initial positions of base and flowing particles (see the module docstring)."""
    check_scene(scene)
    rng = np.random.default_rng(seed)
    dem = scene.dem
    lx, lz = (float(w) for w in dem["base"])
    d_b = float(dem["base_roughness"]["d"])
    n_species = len(scene.species)

    # base particles: random non-overlapping positions in a loose slab above the wall at y = 0
    n_base = math.ceil(BASE_MONOLAYERS * 2.0 / math.sqrt(3.0) * lx * lz / d_b ** 2)
    base_pos = random_loose_packing(n_base, d_b, (lx, lz), BASE_SLAB_FRACTION, rng)
    base_top = float(base_pos[:, 1].max()) + 0.5 * d_b

    # flowing spheres: compact packet lattice above the loose base slab
    d = np.asarray(scene.diameters)
    volume_per_area = solid_depth_at_rest(scene.depth, scene.params["phi_max"])
    counts = flowing_counts(scene)
    a_min = LATTICE_GAP * d.max()
    nx, nz = int(lx // a_min), int(lz // a_min)
    cell = (lx / nx, a_min, lz / nz)
    lattice_bottom = base_top + 0.5 * d_b
    species, flow_pos = packet_lattice(counts, d, (nx, nz), cell, lattice_bottom, scene.init, rng)
    n_flow = len(species)
    lattice_top = float(flow_pos[:, 1].max())
    flow_vel = rng.uniform(-LATTICE_VELOCITY, LATTICE_VELOCITY, (n_flow, 3))

    types = np.concatenate([species + 1, np.full(n_base, n_species + 1)])
    diam = np.concatenate([d[species], np.full(n_base, d_b)])
    pos = np.vstack([flow_pos, base_pos])
    vel = np.vstack([flow_vel, np.zeros((n_base, 3))])
    box = (lx, lattice_top + 0.5 * d.max() + a_min, lz)
    return Layout(box=box, types=types, diameters=diam, positions=pos, velocities=vel,
                  counts=tuple(counts), n_base_dropped=n_base, lattice_top=lattice_top,
                  lattice_bottom=lattice_bottom,
                  base_cut=float(dem["base_roughness"]["layers"]) * d_b,
                  solid_volume_per_area=volume_per_area)
