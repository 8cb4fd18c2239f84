"""Write the LAMMPS deck of a scene's DEM chute (``in.chute`` and its include files).

Files of a run directory (see INTERFACES.md, "DEM run directory"):

``in.chute``    the deck, read top to bottom: styles, atoms, contact law, base, settling,
                tilt, flow. Run by hand with ``lmp -in in.chute``.
``in.contact``  pair coefficients of every type pair, neighbour settings and time step
                (included by ``in.chute`` and ``in.resume``).
``in.flow``     the tilted flow stage: gravity, integration, output, ``run ... upto``.
``in.resume``   continue a killed run: ``lmp -in in.resume -var restart restart/chute.N.restart``.
``data.init``   initial atoms (base particles above the wall, flowing spheres on a lattice).
``dem.json``    run metadata for the analysis; ``complete`` is true only after a clean run.
``setup.txt``   written by LAMMPS at the tilt: base surface, atom counts, settling result.
``dump/``       particle frames ``flow.<step>.gz``; ``restart/`` restart files.

The step counter is reset to 0 at the tilt, so ``tilt_step`` is 0 and a frame's time since
the tilt is ``step * dt``.

Planning is apart from writing: :func:`plan_deck` checks the scene and derives every number
of the deck into a typed :class:`DeckPlan` (layout, contact law, time step, step counts,
outputs); :func:`write_deck` turns a plan into the files, one text function per file, each
reading like the deck it writes. :func:`build_deck` does both.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import os
import shutil
import subprocess
import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from scene import Scene, SceneError
from scene.dump import DUMP_DIR, FINISHED_FILE, dump_columns, dump_pattern
from scene.solids import solid_depth, sphere_volume

from . import contact as ct
from .layout import Layout, build_layout, check_scene

RESTART_DIR = "restart"
SETUP_FILE = "setup.txt"
#: time (sqrt(d_s/g)) the base drop may take at most; it needs about 3
BASE_SETTLE_TIME = 20.0
#: the base counts as settled below this mean kinetic energy (m_s g d_s); spheres rolling on
#: the flat wall never come to rest completely, and a little motion frozen in is harmless
BASE_KE = 1e-4
#: how often the settling stages test whether they are done (time units)
SETTLE_CHECK_TIME = 0.1
#: no comment line of a written deck is wider than this (the deck's commands are about as wide)
COMMENT_WIDTH = 92


@dataclasses.dataclass(frozen=True)
class DeckInfo:
    """What :func:`build_deck` wrote and the numbers it derived."""

    workdir: Path
    dt: float                       # time step, sqrt(d_s/g)
    collision_time: float           # shortest pair collision time
    pairs: tuple[ct.PairCoeff, ...]
    counts: dict[str, int]          # flowing particles per species
    n_flowing: int
    n_base_dropped: int             # base particles before trimming (LAMMPS counts the rest)
    end_step: int                   # last step (steps since the tilt)
    dump_steps: int
    restart_steps: int
    dump_format: str                # "custom/gz" or "custom"
    meta: dict[str, Any]            # the content of dem.json as written


@functools.lru_cache(maxsize=None)
def lammps_styles(lmp: str = "lmp") -> frozenset[str]:
    """Dump styles this LAMMPS offers (from ``lmp -h``); empty if lmp cannot be run."""
    try:
        out = subprocess.run([lmp, "-h"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        return frozenset()
    section = out.split("* Dump styles:", 1)[-1].split("* Command styles", 1)[0]
    return frozenset(section.split())


def neighbor_skin(dt: float) -> float:
    """Neighbour skin (d_s): 0.1 at dt = 1e-4 (best at k_n = 2e5, LAMMPS_NOTES.md), growing
    like sqrt(dt) for softer contacts (about 0.18 at k_n = 2e4), at most 0.3."""
    return float(min(0.3, max(0.1, 0.1 * math.sqrt(dt / 1e-4))))


def auto_ranks(n_atoms: int) -> int:
    """MPI ranks for ``dem.mpi_ranks = 0``: one below 5000 atoms (communication eats the gain,
    LAMMPS_NOTES.md), else up to two (the cores of the developers' machine)."""
    return 1 if n_atoms < 5000 else max(1, min(2, os.cpu_count() or 1))


STRESS_TEXT = """\
# per-atom stress x volume of the contacts (pair virial, no kinetic part: the analysis
# takes the velocity fluctuations about each bin's mean from the dumped velocities),
# evaluated only on dump steps; columns xx yy zz xy (LAMMPS sign: minus the pressure tensor
# times volume)
compute         satom all stress/atom NULL virial
"""


def steps(time: float, dt: float) -> int:
    """Whole number of steps (at least 1) covering ``time``."""
    return max(1, int(round(time / dt)))


# ----------------------------------------------------------------------------------------
# the plan: every number of the deck, derived once
# ----------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class StepCounts:
    """Step counts of the deck's stages and outputs (time step ``dt`` of the plan)."""

    thermo: int                  # thermo output (and the blow-up check)
    check: int                   # how often the settling stages test whether they are done
    dump: int
    restart: int
    end: int                     # last step after the tilt (t_end)
    base_min: int                # the base drop runs at least this long (the time to fall)
    base_max: int
    settle_min: int              # the flowing spheres settle at least this long
    settle_max: int


@dataclasses.dataclass(frozen=True)
class Outputs:
    """Particle dumps and restart files of the flow stage."""

    dump_style: str              # "custom/gz", or "custom" when this LAMMPS lacks it
    dump_pattern: str            # relative to the run directory (scene.dump.dump_pattern)
    columns: tuple[str, ...]
    stress: bool                 # per-atom contact stress in the dumps
    dump_interval: float
    restart_interval: float


@dataclasses.dataclass(frozen=True)
class DeckPlan:
    """Everything a deck of one scene and seed holds, before anything is written."""

    scene: Scene
    seed: int
    layout: Layout
    law: ct.ContactLaw
    pairs: tuple[ct.PairCoeff, ...]
    wall: ct.PairCoeff           # a base sphere against the flat wall at y = 0
    dt: float
    steps: StepCounts
    outputs: Outputs
    base_d: float
    base_layers: float
    settle_ke: float             # the flowing spheres count as settled below this (m_s g d_s)
    settle_max_time: float
    settle_min_time: float
    v_limit: float               # a sphere faster than this (sqrt(g d_s)) is a blow-up

    @property
    def n_types(self) -> int:
        return len(self.scene.species) + 1

    @property
    def base_type(self) -> int:
        return self.n_types

    @property
    def flow_types(self) -> str:
        return " ".join(str(t) for t in range(1, self.n_types))

    @property
    def collision_time(self) -> float:
        return min(p.collision_time for p in self.pairs)


def plan_deck(scene: Scene, seed: int, lmp: str = "lmp", law: ct.ContactLaw | None = None) -> DeckPlan:
    """Check ``scene`` and derive the deck of one seed (nothing is written).

    ``law``: the contact law (default: the scene's ``dem.contact``, :func:`contact.contact_law`).

    Raises
    ------
    scene.SceneError
        On bad input, naming the field.
    """
    check_scene(scene)
    dem = scene.dem
    layout = build_layout(scene, seed)
    n_types = len(scene.species) + 1
    d_b = float(dem["base_roughness"]["d"])
    law = law or ct.contact_law(dem["contact"])
    pairs = tuple(law.pairs(scene.diameters, d_b))
    dt = law.time_step(pairs)
    sampling, settle = dem["sampling"], dem["settle"]
    # the free fall of the top of the lattice, plus time to bounce and pack
    settle_min_time = math.sqrt(2.0 * layout.lattice_top) + 2.0
    if settle_min_time >= settle["max_time"]:
        raise SceneError(scene.origin, "dem.settle.max_time",
                         f"{settle['max_time']:g} is too short: the lattice needs about {settle_min_time:.3g} to fall")
    base_min_time = math.sqrt(2.0 * float(layout.positions[layout.types == n_types, 1].max())) + 1.0
    styles = lammps_styles(lmp)
    gz = "custom/gz" in styles or not styles
    return DeckPlan(
        scene=scene, seed=int(seed), layout=layout, law=law, pairs=pairs, wall=law.wall(d_b), dt=dt,
        steps=StepCounts(
            thermo=steps(sampling["thermo_interval"], dt), check=steps(SETTLE_CHECK_TIME, dt),
            dump=steps(sampling["dump_interval"], dt), restart=steps(sampling["restart_interval"], dt),
            end=steps(scene.t_end, dt), base_min=steps(base_min_time, dt),
            base_max=steps(max(BASE_SETTLE_TIME, 2 * base_min_time), dt),
            settle_min=steps(settle_min_time, dt), settle_max=steps(settle["max_time"], dt)),
        outputs=Outputs(dump_style="custom/gz" if gz else "custom", dump_pattern=dump_pattern(gz),
                        columns=dump_columns(bool(sampling["stress"])), stress=bool(sampling["stress"]),
                        dump_interval=float(sampling["dump_interval"]),
                        restart_interval=float(sampling["restart_interval"])),
        base_d=d_b, base_layers=float(dem["base_roughness"]["layers"]),
        settle_ke=float(settle["ke_per_particle"]), settle_max_time=float(settle["max_time"]),
        settle_min_time=settle_min_time,
        # no particle outruns free sliding down the slope (or the initial fall) by 2x
        v_limit=max(100.0, 2.0 * scene.t_end * math.sin(scene.theta), 4.0 * math.sqrt(2 * layout.lattice_top)),
    )


# ----------------------------------------------------------------------------------------
# the files: one text per file, read top to bottom like the deck
# ----------------------------------------------------------------------------------------
STYLES = """\
# -- units and styles: lengths in d_s, masses in m_s (density 6/pi), time in sqrt(d_s/g)
# x streamwise, y normal to the base, z spanwise; periodic in x and z, the floor fixed at
# y = 0 and the top shrink-wrapped; ghost atoms carry velocities (needed by pair granular).
# newton on computes each pair with a ghost once: ~1.4x faster than off on one rank in a
# 10 x 10 box (bench/in.chute uses off)
units           lj
atom_style      sphere
dimension       3
boundary        p fm p
newton          on
comm_modify     vel yes
# ranks split the base (x, z) only: splitting along y was slower (LAMMPS_NOTES.md)
processors      * 1 *
"""


def comment(text: str, indent: str = "", hang: str = "") -> str:
    """``text`` as deck comment lines no wider than :data:`COMMENT_WIDTH`: ``indent`` after the
    ``#`` of every line, ``hang`` more on the continuation lines."""
    return "\n".join(textwrap.wrap(text, COMMENT_WIDTH, initial_indent=f"#{indent} ",
                                    subsequent_indent=f"#{indent} {hang}", break_on_hyphens=False)) + "\n"


def contact_text(law: ct.ContactLaw, pairs, dt: float) -> str:
    """``in.contact``: one ``pair_coeff`` per type pair with its damping, neighbour lists, dt."""
    t_c = min(p.collision_time for p in pairs)
    lines = [f"# {line}" for line in law.comment()]
    for p in pairs:
        lines.append(f"# pair {p.i}-{p.j}: m_eff = {p.m_eff:.6g}, collision time {p.collision_time:.6g}")
        lines.append(f"pair_coeff {p.i} {p.j} {law.pair_args(p)}")
    skin = neighbor_skin(dt)
    lines += [
        "",
        "# Neighbour lists: skin {:.3g} d_s, rebuilt when needed, checked every step".format(skin),
        f"neighbor        {skin:.3g} bin",
        "neigh_modify    delay 0 every 1 check yes",
        "",
        f"# Time step = shortest collision time / {law.collision_steps:g}, rounded down to 1/n:",
        f"#   t_c = {t_c:.6g}, dt = {dt:.8g} ({round(1 / dt)} steps per unit time)",
        f"timestep        {dt:.12g}",
        f'print           "contact: shortest collision time {t_c:.6g}, time step {dt:.8g}"',
        "",
    ]
    return "\n".join(lines)


def write_data(path: Path, layout: Layout, n_types: int, density: float = ct.DENSITY, title: str = "") -> None:
    """LAMMPS data file (atom_style sphere: id type diameter density x y z) with velocities."""
    lx, ly, lz = layout.box
    n = len(layout.types)
    ids = np.arange(1, n + 1)
    with open(path, "w") as fh:
        fh.write(f"LAMMPS data file: {title}\n\n{n} atoms\n{n_types} atom types\n\n")
        fh.write(f"0 {lx:.10g} xlo xhi\n0 {ly:.10g} ylo yhi\n0 {lz:.10g} zlo zhi\n\nAtoms # sphere\n\n")
        atoms = np.column_stack([ids, layout.types, layout.diameters, np.full(n, density), layout.positions])
        np.savetxt(fh, atoms, fmt=["%d", "%d", "%.10g", "%.12g", "%.10g", "%.10g", "%.10g"])
        fh.write("\nVelocities\n\n")
        np.savetxt(fh, np.column_stack([ids, layout.velocities, np.zeros((n, 3))]),
                   fmt=["%d"] + ["%.8g"] * 6)


def flow_text(plan: DeckPlan) -> str:
    """``in.flow``: the tilted stage, shared by ``in.chute`` and ``in.resume``."""
    theta_deg, th = plan.scene.theta_deg, plan.scene.theta
    base, n, out = plan.base_type, plan.steps, plan.outputs
    return f"""\
# Flow stage at theta = {theta_deg:g} degrees (t = 0 at the tilt = step 0).
# Included by in.chute after settling and by in.resume after read_restart.

# the base: frozen, its self-pairs never enter the neighbour lists
group           flow type {plan.flow_types}
group           base type {base}
fix             freeze base freeze
neigh_modify    exclude none
neigh_modify    exclude type {base} {base}

# the flat wall under the base: a small sphere that slips through a hole in the one-layer
# base rests on it inside the base instead of leaving the box (LAMMPS: "Lost atoms")
fix             floor flow wall/gran granular {plan.law.pair_args(plan.wall)} yplane 0 NULL

# the tilt: gravity g = 1 turned by theta (x downhill, y into the base), applied to the flow
fix             grav flow gravity 1.0 vector {math.sin(th):.15g} {-math.cos(th):.15g} 0
fix             move flow nve/sphere

# progress: time since the tilt, mean downhill velocity and kinetic energy of the flowing
# spheres; a blow-up (any speed above {plan.v_limit:g} sqrt(g d_s)) stops the job with an error
variable        t equal step*dt
variable        vx_mean equal vcm(flow,x)
variable        ke_flow equal ke(flow)/count(flow)
variable        speed atom sqrt(vx*vx+vy*vy+vz*vz)
compute         vmax all reduce max v_speed
variable        vmax equal c_vmax
thermo_style    custom step v_t atoms v_vx_mean v_ke_flow v_vmax cpuremain
thermo_modify   lost error norm no flush yes
thermo          {n.thermo}
fix             blowup all halt {n.thermo} v_vmax > {plan.v_limit:g} error hard

# output: particle frames every {out.dump_interval:g} time units ({n.dump} steps),
# flowing and base atoms; restart files every {out.restart_interval:g} ({n.restart} steps)
{STRESS_TEXT if out.stress else ""}dump            frames all {out.dump_style} {n.dump} {out.dump_pattern} {' '.join(out.columns)}
dump_modify     frames sort id
restart         {n.restart} {RESTART_DIR}/chute.*.restart

# run to t_end = {plan.scene.t_end:g} (step {n.end}); 'upto' makes a resumed run stop there too
run             {n.end} upto
print           "finished step $(step) time $(step*dt)" file {FINISHED_FILE}
"""


def start_shear_text(surface_velocity: float) -> str:
    """Commands giving the settled layer a linear downhill velocity profile at the tilt (none for 0)."""
    if surface_velocity <= 0:
        return ""
    return comment(f"start-up shear (dem.start_shear): downhill velocity {surface_velocity:g} sqrt(g d_s) at "
                   "the surface, falling linearly to zero at the base, added to the settled spheres (surface: "
                   "twice the centre of mass height, not the highest sphere, which may still bounce)", "   ") + f"""\
variable        y_top equal $(2.0*xcm(flow,y)-v_base_surface_y)
variable        v_start atom {surface_velocity:.10g}*(y>v_base_surface_y)*(y-v_base_surface_y)/(v_y_top-v_base_surface_y)
velocity        flow set v_v_start NULL NULL sum yes
"""


def chute_text(plan: DeckPlan) -> str:
    """``in.chute``: styles, atoms, contact law, the rough base, settling, the tilt, the flow."""
    sc, layout, n = plan.scene, plan.layout, plan.steps
    base, seed = plan.base_type, plan.seed
    species = "".join(f"#   type {k + 1} = {s.name} (d = {s.d:g}, f = {s.fraction:g}, {layout.counts[k]} spheres)\n"
                      for k, s in enumerate(sc.species))
    return f"""\
# LAMMPS deck for scene '{sc.name}' (variant {sc.variant or 'as given'}), seed {seed}.
# Written by lammps_inputs; periodic chute of the paper's DEM (MODEL.md, DEM section).
# Species (frozen base: type {base}, d = {plan.base_d:g}):
{species}\
# Run by hand:   lmp -in in.chute               (from the start)
#                lmp -in in.resume -var restart restart/chute.<step>.restart   (resume)
# Files: in.contact (pair coefficients, time step), in.flow (tilted stage),
#        data.init (atoms).

log             log.lammps append
{STYLES}
# -- atoms: base particles on a loose lattice just above y = 0, flowing spheres on a cubic
#    lattice above them without contacts (arrangement: {sc.init}); box {layout.box[0]:g} x {layout.box[2]:g}
read_data       data.init
group           flow type {plan.flow_types}
group           base type {base}

# -- contact law, neighbour lists, time step
pair_style      granular
include         in.contact
thermo          {n.thermo}

{comment(f"-- 1. the rough base: drop the base particles onto a flat frictional wall at y = 0, let them "
         f"settle (mean kinetic energy below {BASE_KE:g}: spheres on a flat wall keep rolling), delete those "
         f"stacked above {plan.base_layers:g} base diameter(s), then freeze them.", hang="   ")}\
#    (Particles frozen before settling leave gaps that flowing spheres wedge into.)
velocity        base create 0.5 {seed + 1} dist uniform mom yes
fix             floor base wall/gran granular {plan.law.pair_args(plan.wall)} yplane 0 NULL
fix             grav base gravity 1.0 vector 0 -1 0
fix             move base nve/sphere
variable        ke_base equal ke(base)/count(base)
variable        s0 equal $(step)
variable        base_settled equal (v_ke_base<{BASE_KE:g})&&(step>v_s0+{n.base_min})
thermo_style    custom step atoms v_ke_base cpuremain
thermo_modify   lost error norm no flush yes
fix             settled all halt {n.check} v_base_settled > 0.5 error continue
run             {n.base_max}
unfix           settled
unfix           move
unfix           grav
unfix           floor
region          above_base block INF INF {layout.base_cut:.6g} INF INF INF
group           base_high region above_base
group           base_extra intersect base base_high
delete_atoms    group base_extra compress no
group           base_high delete
group           base_extra delete
fix             freeze base freeze
neigh_modify    exclude type {base} {base}
velocity        base set 0 0 0
# the model's y = 0: mean top of the base spheres
variable        base_surface_y equal $(xcm(base,y)+{0.5 * plan.base_d:.10g})
print           "base: $(count(base)) frozen particles, surface at y = ${{base_surface_y}}"

# -- 2. settle the flowing spheres at theta = 0 until their mean kinetic energy is below
#    {plan.settle_ke:g} m_s g d_s (not before {plan.settle_min_time:.3g}, the time to fall; at most {plan.settle_max_time:g})
fix             grav flow gravity 1.0 vector 0 -1 0
fix             move flow nve/sphere
fix             settle_floor flow wall/gran granular {plan.law.pair_args(plan.wall)} yplane 0 NULL
variable        ke_flow equal ke(flow)/count(flow)
variable        s1 equal $(step)
variable        flow_settled equal (v_ke_flow<{plan.settle_ke:g})&&(step>v_s1+{n.settle_min})
fix             settled all halt {n.check} v_flow_settled > 0.5 error continue
thermo_style    custom step atoms v_ke_flow cpuremain
thermo_modify   lost error norm no flush yes
run             {n.settle_max}
unfix           settled
unfix           settle_floor
print           "base_surface_y ${{base_surface_y}}" file {SETUP_FILE}
print           "n_base $(count(base))" append {SETUP_FILE}
print           "n_flowing $(count(flow))" append {SETUP_FILE}
print           "settle_steps $(step-v_s1)" append {SETUP_FILE}
print           "settle_ke_per_particle $(v_ke_flow)" append {SETUP_FILE}
print           "lowest_flowing_y $(bound(flow,ymin))" append {SETUP_FILE}
print           "settled $(v_ke_flow<{plan.settle_ke:g})" append {SETUP_FILE}

# -- 3. the tilt: t = 0 here; the step counter restarts at 0 and the state is saved
{start_shear_text(sc.start_shear)}reset_timestep  0
write_restart   {RESTART_DIR}/chute.0.restart
include         in.flow
"""


def resume_text() -> str:
    """``in.resume``: continue a killed run from a restart file of the flow stage."""
    return f"""\
# Resume a killed run of in.chute from one of its restart files:
#   lmp -in in.resume -var restart {RESTART_DIR}/chute.<step>.restart
# Restart files keep atoms, groups, box and contact history, not fixes, outputs or pair
# coefficients: those are given again (in.contact, in.flow). The pair style is given again
# too: restored from a restart (LAMMPS 20220106) it has a zero cutoff and finds no contacts.
log             log.lammps append
processors      * 1 *
newton          on
read_restart    ${{restart}}
pair_style      granular
comm_modify     vel yes
include         in.contact
include         in.flow
"""


def deck_meta(plan: DeckPlan) -> dict[str, Any]:
    """The content of ``dem.json`` of a freshly written deck (INTERFACES.md)."""
    sc, layout = plan.scene, plan.layout
    placed = np.asarray(layout.counts) * sphere_volume(sc.diameters)
    stress = plan.outputs.stress
    return {
        "scene": sc.name,
        "deck_key": deck_key(sc, plan.seed),
        "variant": sc.variant,
        "species": [{"name": s.name, "d": s.d, "type": k + 1, "fraction": s.fraction, "count": int(n),
                     "fraction_placed": float(placed[k] / placed.sum())}
                    for k, (s, n) in enumerate(zip(sc.species, layout.counts))],
        "base_type": plan.base_type,
        "base_d": plan.base_d,
        "base_surface_y": None,
        "dt": plan.dt,
        "tilt_step": 0,
        "end_step": plan.steps.end,
        "t_end": sc.t_end,
        "theta": sc.theta_deg,
        "init": sc.init,
        "box": list(layout.box),
        "seed": plan.seed,
        "n_atoms": {"flowing": int(sum(layout.counts)), "base": None},
        "solid_volume_per_area": solid_depth(placed.sum(), layout.box[0] * layout.box[2]),
        "density": ct.DENSITY,
        "contact": {**dict(sc.dem["contact"]), "collision_time_min": plan.collision_time,
                    "damping": {f"{p.i}-{p.j}": p.damping for p in plan.pairs}},
        "dump": {"pattern": plan.outputs.dump_pattern, "interval_steps": plan.steps.dump,
                 "columns": list(plan.outputs.columns),
                 "stress": stress,
                 "stress_units": "per-atom virial stress x volume (m_s g d_s), contact part only; "
                                 "kinetic part from the velocities" if stress else None},
        "restart_interval_steps": plan.steps.restart,
        "mpi_ranks": sc.dem["mpi_ranks"] or auto_ranks(len(layout.types)),
        "complete": False,
    }


def write_deck(plan: DeckPlan, workdir: str | Path) -> DeckInfo:
    """Write a planned deck into ``workdir`` (created if missing; old outputs removed)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for name in (DUMP_DIR, RESTART_DIR):
        shutil.rmtree(workdir / name, ignore_errors=True)
        (workdir / name).mkdir()
    for name in ("log.lammps", SETUP_FILE, FINISHED_FILE):
        (workdir / name).unlink(missing_ok=True)
    sc, layout = plan.scene, plan.layout
    write_data(workdir / "data.init", layout, plan.n_types, title=f"{sc.name} seed {plan.seed}")
    (workdir / "in.contact").write_text(contact_text(plan.law, plan.pairs, plan.dt))
    (workdir / "in.flow").write_text(flow_text(plan))
    (workdir / "in.resume").write_text(resume_text())
    (workdir / "in.chute").write_text(chute_text(plan))
    meta = deck_meta(plan)
    write_meta(workdir, meta)
    return DeckInfo(workdir=workdir, dt=plan.dt, collision_time=plan.collision_time, pairs=plan.pairs,
                    counts={s.name: int(n) for s, n in zip(sc.species, layout.counts)},
                    n_flowing=int(sum(layout.counts)), n_base_dropped=layout.n_base_dropped,
                    end_step=plan.steps.end, dump_steps=plan.steps.dump, restart_steps=plan.steps.restart,
                    dump_format=plan.outputs.dump_style, meta=meta)


def build_deck(scene: Scene, seed: int, workdir: str | Path, lmp: str = "lmp") -> DeckInfo:
    """Validate ``scene`` and write its DEM deck and initial data into ``workdir``.

    Parameters
    ----------
    scene : scene.Scene
        A DEM scene (``dem`` section present), usually ``scene.at_variant("small")``.
    seed : int
        Random seed of the initial arrangement and the base drop.
    workdir : path
        Run directory; created if missing. Old outputs of a previous deck are removed.
    lmp : str
        LAMMPS executable, asked only whether it has ``dump custom/gz``.

    Returns
    -------
    DeckInfo

    Raises
    ------
    scene.SceneError
        On bad input (the message names the field), before anything is written.
    """
    return write_deck(plan_deck(scene, seed, lmp), workdir)


def deck_key(scene: Scene, seed: int) -> str:
    """Fingerprint of a resolved scene and seed: a deck with the same key is the same run."""
    blob = json.dumps({"scene": scene.to_dict(), "seed": int(seed)}, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def write_meta(workdir: Path, meta: dict) -> None:
    """Write ``dem.json`` atomically (a reader never sees half a file)."""
    tmp = Path(workdir) / "dem.json.tmp"
    tmp.write_text(json.dumps(meta, indent=2) + "\n")
    tmp.replace(Path(workdir) / "dem.json")


def read_meta(workdir: str | Path) -> dict:
    return json.loads((Path(workdir) / "dem.json").read_text())
