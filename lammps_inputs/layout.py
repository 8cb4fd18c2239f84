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
the deck. The flowing spheres start above them on a cubic lattice whose spacing exceeds the
largest diameter (no contacts, also across the periodic x and z boundaries), filled layer by
layer from the bottom: shuffled (``mixed``), smallest first (``snb``) or largest first (``lnb``).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from scene import Scene, SceneError, check_dem_run, resolve_mapping
from scene.solids import solid_depth_at_rest, sphere_volume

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


def planned_ranks(scene: Scene) -> int:
    """MPI ranks a scene's run will use: ``dem.mpi_ranks``, or by its size (see ``deck.auto_ranks``)."""
    from .deck import auto_ranks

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

    dt = ct.time_step(ct.pair_table(d, float(rough["d"]), contact), contact["collision_steps"])
    for key in ("dump_interval", "restart_interval", "thermo_interval"):
        if sampling[key] < dt:
            raise SceneError(origin, f"dem.sampling.{key}",
                             f"{sampling[key]:g} is shorter than the time step {dt:.4g} (shortest collision "
                             f"time / dem.contact.collision_steps)")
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

    # flowing spheres: cubic lattice above the base lattice
    d = np.asarray(scene.diameters)
    volume_per_area = solid_depth_at_rest(scene.depth, scene.params["phi_max"])
    counts = flowing_counts(scene)
    species = np.repeat(np.arange(n_species), counts)
    if scene.init == "mixed":
        rng.shuffle(species)
    else:
        # stable sort by diameter: snb puts the smallest at the bottom, lnb the largest
        key = d[species] if scene.init == "snb" else -d[species]
        species = species[np.argsort(key, kind="stable")]
    a_min = LATTICE_GAP * d.max()
    nx, nz = int(lx // a_min), int(lz // a_min)
    sx, sz = lx / nx, lz / nz
    sy = max(sx, sz)
    per_layer = nx * nz
    n_flow = len(species)
    sites = np.arange(n_flow)
    layer, in_layer = sites // per_layer, sites % per_layer
    # shuffle the sites within each layer, so a partly filled layer is filled at random
    for lay in np.unique(layer):
        idx = np.flatnonzero(layer == lay)
        in_layer[idx] = rng.permutation(per_layer)[: len(idx)]
    y0 = base_top + 0.5 * sy + 0.5 * d_b
    flow_pos = np.column_stack([
        (in_layer % nx + 0.5) * sx,
        y0 + layer * sy,
        (in_layer // nx + 0.5) * sz,
    ])
    lattice_top = float(flow_pos[:, 1].max())
    flow_vel = rng.uniform(-LATTICE_VELOCITY, LATTICE_VELOCITY, (n_flow, 3))

    types = np.concatenate([species + 1, np.full(n_base, n_species + 1)])
    diam = np.concatenate([d[species], np.full(n_base, d_b)])
    pos = np.vstack([flow_pos, base_pos])
    vel = np.vstack([flow_vel, np.zeros((n_base, 3))])
    box = (lx, lattice_top + 0.5 * d.max() + sy, lz)
    return Layout(box=box, types=types, diameters=diam, positions=pos, velocities=vel,
                  counts=tuple(counts), n_base_dropped=n_base, lattice_top=lattice_top,
                  base_cut=float(dem["base_roughness"]["layers"]) * d_b,
                  solid_volume_per_area=volume_per_area)
