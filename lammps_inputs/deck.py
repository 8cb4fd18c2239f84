"""Write the LAMMPS deck of a scene's DEM chute (``in.chute`` and its include files).

Files of a run directory (see docs/INTERFACES.md, "DEM run directory"):

``in.chute``    the deck, read top to bottom: settling (``in.settle``, or a shared settled
                bed), tilt, flow. Run by hand with ``lmp -in in.chute``.
``in.settle``   styles, atoms, contact law, the rough base, settling (a drag-limited pour,
                then free settling); stops LAMMPS with exit status 3 if the layer did not
                settle, else writes ``bed.restart`` and ``bed.vars`` (the settled bed).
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
from .layout import Layout, auto_ranks, build_layout, check_scene

RESTART_DIR = "restart"
SETUP_FILE = "setup.txt"
#: the run directory's record of its LAMMPS attempts and their wall times (written by the workflow's dem_run)
ATTEMPTS_FILE = "attempts.json"
#: time (sqrt(d_s/g)) the base drop may take at most; it needs about 3
BASE_SETTLE_TIME = 20.0
#: the base counts as settled below this mean kinetic energy (m_s g d_s); spheres rolling on
#: the flat wall never come to rest completely, and a little motion frozen in is harmless
BASE_KE = 1e-4
#: how often the settling stages test whether they are done (time units)
SETTLE_CHECK_TIME = 0.1
#: terminal speed (sqrt(g d_s)) of a falling sphere under the drag of the pour (fix viscous,
#: gamma proportional to each sphere's mass): the lattice comes down at about this speed and
#: lands gently (free fall from the 45 d_s lattice of an 8 x 8 small scene hits at 9.5)
POUR_SPEED = 3.0
#: free settling (no drag, the paper's procedure) after the pour lasts at least this long
FREE_SETTLE_MIN_TIME = 2.0
#: gap (d_s) between the highest base sphere and the lowered lattice
LATTICE_BASE_GAP = 0.05
#: the settle stage's exit status when the layer never settled (or sank into the base):
#: LAMMPS stops before the tilt (run.py turns it into a LammpsError naming the reason)
NOT_SETTLED_STATUS = 3
BED_RESTART = "bed.restart"
BED_VARS = "bed.vars"
#: the settled bed as one dump frame (scene.dump.read_frame reads it)
BED_DUMP = "bed.dump"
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
    meta: dict[str, Any]            # the content of dem.json as written (or kept)
    kept_run: bool = False          # the directory held this very deck: its run was kept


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
    """Neighbour skin (d_s): 0.1 at dt = 1e-4 (best at k_n = 2e5, docs/dem.md), growing
    like sqrt(dt) for softer contacts (about 0.18 at k_n = 2e4), at most 0.3."""
    return float(min(0.3, max(0.1, 0.1 * math.sqrt(dt / 1e-4))))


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
    settle_min: int              # the flowing spheres settle at least this long (pour + free)
    settle_max: int              # pour and free settling together at most this long
    pour_min: int                # the pour (with drag) lasts at least this long
    free_min: int                # free settling lasts at least this long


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
    base_d: float
    base_layers: float
    settle_ke: float             # the flowing spheres count as settled below this (m_s g d_s)
    settle_max_time: float
    settle_min_time: float
    v_limit: float               # a sphere faster than this (sqrt(g d_s)) is a blow-up
    lmp: str = "lmp"             # the LAMMPS binary whose dump styles decide the dump format

    @functools.cached_property
    def outputs(self) -> Outputs:
        """Dumps and restarts of the flow stage; the dump style asks ``lmp -h`` (0.4 s), so only
        a deck that is written asks (the workflow plans every calibration deck as it starts, for
        the settle keys of :func:`settle_key`, which do not depend on it)."""
        sampling = self.scene.dem["sampling"]
        styles = lammps_styles(self.lmp)
        gz = "custom/gz" in styles or not styles
        return Outputs(dump_style="custom/gz" if gz else "custom", dump_pattern=dump_pattern(gz),
                       columns=dump_columns(bool(sampling["stress"])), stress=bool(sampling["stress"]),
                       dump_interval=float(sampling["dump_interval"]),
                       restart_interval=float(sampling["restart_interval"]))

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
    # the pour: the top of the lowered lattice comes down onto the layer (about the scene's
    # depth) at about POUR_SPEED, plus time to pack; then at least FREE_SETTLE_MIN_TIME free
    pour_min_time = max(0.0, layout.lattice_top - layout.lattice_bottom - scene.depth) / POUR_SPEED + 2.0
    settle_min_time = pour_min_time + FREE_SETTLE_MIN_TIME
    if settle_min_time >= settle["max_time"]:
        raise SceneError(scene.origin, "dem.settle.max_time",
                         f"{settle['max_time']:g} is too short: the lattice needs about {settle_min_time:.3g} to "
                         "come down and settle")
    base_min_time = math.sqrt(2.0 * float(layout.positions[layout.types == n_types, 1].max())) + 1.0
    return DeckPlan(
        scene=scene, seed=int(seed), layout=layout, law=law, pairs=pairs, wall=law.wall(d_b), dt=dt,
        steps=StepCounts(
            thermo=steps(sampling["thermo_interval"], dt), check=steps(SETTLE_CHECK_TIME, dt),
            dump=steps(sampling["dump_interval"], dt), restart=steps(sampling["restart_interval"], dt),
            end=steps(scene.t_end, dt), base_min=steps(base_min_time, dt),
            base_max=steps(max(BASE_SETTLE_TIME, 2 * base_min_time), dt),
            settle_min=steps(settle_min_time, dt), settle_max=steps(settle["max_time"], dt),
            pour_min=steps(pour_min_time, dt), free_min=steps(FREE_SETTLE_MIN_TIME, dt)),
        base_d=d_b, base_layers=float(dem["base_roughness"]["layers"]),
        settle_ke=float(settle["ke_per_particle"]), settle_max_time=float(settle["max_time"]),
        settle_min_time=settle_min_time,
        # no particle outruns free sliding down the slope (or the initial fall) by 2x
        v_limit=max(100.0, 2.0 * scene.t_end * math.sin(scene.theta), 4.0 * math.sqrt(2 * layout.lattice_top)),
        lmp=lmp,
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
# ranks split the base (x, z) only: splitting along y was slower (docs/dem.md)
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

# the flowing spheres' floor at the base's top-layer mean centre height (floor_y, from the
# settling): a sphere over a gap of the base rests about level with the base surface
# instead of sinking into the base (or leaving the box: "Lost atoms")
fix             floor flow wall/gran granular {plan.law.pair_args(plan.wall)} yplane ${{floor_y}} NULL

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


SETUP_KEYS = ("base_surface_y", "n_base", "n_flowing", "pour_steps", "settle_steps", "settle_ke_per_particle",
              "lowest_flowing_y", "n_below_surface", "settled")


def header_text(plan: DeckPlan) -> str:
    """The deck's opening comment: scene, species, how to run it (its text is kept byte for byte, so
    that decks stay identical across versions: "MODEL.md" there is docs/model.md)."""
    sc, layout = plan.scene, plan.layout
    species = "".join(f"#   type {k + 1} = {s.name} (d = {s.d:g}, f = {s.fraction:g}, {layout.counts[k]} spheres)\n"
                      for k, s in enumerate(sc.species))
    return f"""\
# LAMMPS deck for scene '{sc.name}' (variant {sc.variant or 'as given'}), seed {plan.seed}.
# Written by lammps_inputs; periodic chute of the paper's DEM (MODEL.md, DEM section).
# Species (frozen base: type {plan.base_type}, d = {plan.base_d:g}):
{species}\
# Run by hand:   lmp -in in.chute               (from the start)
#                lmp -in in.resume -var restart restart/chute.<step>.restart   (resume)
# Files: in.settle (atoms, base, settling), in.contact (pair coefficients, time step),
#        in.flow (tilted stage), data.init (atoms).

log             log.lammps append
"""


def setup_file_text() -> str:
    """Commands writing ``setup.txt`` from the ``setup_*`` variables of the settled bed."""
    lines = [f'print           "{SETUP_KEYS[0]} ${{setup_{SETUP_KEYS[0]}}}" file {SETUP_FILE}']
    lines += [f'print           "{k} ${{setup_{k}}}" append {SETUP_FILE}' for k in SETUP_KEYS[1:]]
    return "\n".join(lines) + "\n"


def settle_text(plan: DeckPlan) -> str:
    """``in.settle``: styles, atoms, contact law, the rough base, settling; stops LAMMPS (exit
    status :data:`NOT_SETTLED_STATUS`) when the layer did not settle, else saves the bed."""
    sc, layout, n = plan.scene, plan.layout, plan.steps
    base, seed = plan.base_type, plan.seed
    drag = " ".join(f"scale {k + 1} {d ** 3:.10g}" for k, d in enumerate(sc.diameters))
    return f"""\
# Settling of scene '{sc.name}' (variant {sc.variant or 'as given'}), seed {seed}: the rough base,
# then the flowing layer at theta = 0. Included by in.chute; alone (lmp -in in.settle) it
# makes the settled bed {BED_RESTART} that tilted runs of other angles can start from.
{STYLES}
# -- atoms: base particles in a loose slab just above y = 0, flowing spheres above them on
#    a compact lattice without contacts (arrangement: {sc.init}); box {layout.box[0]:g} x {layout.box[2]:g}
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
# the top layer of the base: centres within one base diameter of the cut (a one-layer base: all)
region          base_top_layer block INF INF {layout.base_cut - plan.base_d:.6g} INF INF INF
group           base_top_region region base_top_layer
group           base_top intersect base base_top_region
group           base_top_region delete
# the model's y = 0: mean top of the top layer's spheres
variable        base_surface_y equal $(xcm(base_top,y)+{0.5 * plan.base_d:.10g})
{comment("the flowing spheres' floor: a flat wall at the top layer's mean centre height, so a "
         "sphere over a gap of the base rests about level with the base surface instead of "
         "sinking inside the base", "")}\
variable        floor_y equal $(xcm(base_top,y))
print           "base: $(count(base)) frozen particles, surface at y = ${{base_surface_y}}"

{comment(f"-- 2. settle the flowing spheres at theta = 0. The lattice is lowered onto the frozen base "
         f"(its bottom {LATTICE_BASE_GAP:g} d_s above the highest base sphere), then poured: gravity with a "
         f"drag (fix viscous, gamma = m / {POUR_SPEED:g}: terminal speed {POUR_SPEED:g} sqrt(g d_s) for "
         f"every size) until the mean kinetic energy per flowing sphere is below {plan.settle_ke:g} m_s g d_s "
         f"(not before {plan.steps.pour_min * plan.dt:.3g}); then free settling without drag, the paper's, "
         f"at least {FREE_SETTLE_MIN_TIME:g} and until it is below {plan.settle_ke:g} again; both together "
         f"at most {plan.settle_max_time:g} (dem.settle.max_time).", hang="   ")}\
displace_atoms  flow move 0 $(bound(base,ymax)+{0.5 * plan.base_d + LATTICE_BASE_GAP:.10g}-{layout.lattice_bottom:.10g}) 0 units box
fix             grav flow gravity 1.0 vector 0 -1 0
fix             move flow nve/sphere
fix             settle_floor flow wall/gran granular {plan.law.pair_args(plan.wall)} yplane ${{floor_y}} NULL
fix             pour_drag flow viscous {1.0 / POUR_SPEED:.10g} {drag}
variable        ke_flow equal ke(flow)/count(flow)
variable        s1 equal $(step)
variable        poured equal (v_ke_flow<{plan.settle_ke:g})&&(step>v_s1+{n.pour_min})
fix             settled all halt {n.check} v_poured > 0.5 error continue
thermo_style    custom step atoms v_ke_flow cpuremain
thermo_modify   lost error norm no flush yes
thermo          {steps(1.0, plan.dt)}
run             {n.settle_max}
unfix           settled
unfix           pour_drag
variable        s2 equal $(step)
variable        flow_settled equal (v_ke_flow<{plan.settle_ke:g})&&(step>v_s2+{n.free_min})
fix             settled all halt {n.check} v_flow_settled > 0.5 error continue
run             $(v_s1+{n.settle_max}:%.0f) upto
unfix           settled
unfix           settle_floor
unfix           move
unfix           grav
# a flowing sphere whose centre lies below the floor plus its radius (less 0.05 d_s) has sunk
# into the base
region          below_surface block INF INF INF $(v_floor_y+{0.5 * min(sc.diameters) - 0.05:.10g}) INF INF
variable        setup_base_surface_y equal ${{base_surface_y}}
variable        setup_n_base equal $(count(base))
variable        setup_n_flowing equal $(count(flow))
variable        setup_pour_steps equal $(v_s2-v_s1)
variable        setup_settle_steps equal $(step-v_s1)
variable        setup_settle_ke_per_particle equal $(v_ke_flow)
variable        setup_lowest_flowing_y equal $(bound(flow,ymin))
variable        setup_n_below_surface equal $(count(flow,below_surface))
variable        setup_settled equal $((v_ke_flow<{plan.settle_ke:g})&&(count(flow,below_surface)==0))
{setup_file_text()}\
if "${{setup_settled}} == 0" then &
   "print 'not settled: mean kinetic energy per flowing sphere ${{setup_settle_ke_per_particle}} (settled below {plan.settle_ke:g}), ${{setup_n_below_surface}} flowing spheres below the base surface, after $(v_setup_settle_steps*dt) time units (dem.settle.max_time {plan.settle_max_time:g})'" &
   "quit {NOT_SETTLED_STATUS}"
# the settled bed, for tilted runs of other angles (a restart keeps atoms, groups, contact
# history; bed.vars the base surface and the settling record)
write_restart   {BED_RESTART}
write_dump      all custom {BED_DUMP} {' '.join(dump_columns(False))} modify sort id
print           "variable        base_surface_y equal ${{base_surface_y}}" file {BED_VARS}
print           "variable        floor_y equal ${{floor_y}}" append {BED_VARS}
""" + "".join(f'print           "variable        setup_{k} equal ${{setup_{k}}}" append {BED_VARS}\n'
              for k in SETUP_KEYS)


def bed_text(plan: DeckPlan, bed: str) -> str:
    """Commands that start a tilted run from a shared settled bed (``bed``: its directory,
    relative to the run directory) instead of settling."""
    return f"""\
# -- 1-2. the settled bed of this composition and seed, shared with the other angles
#    ({bed}: written by its in.settle; same atoms, base and contact law as this deck)
processors      * 1 *
newton          on
read_restart    {bed}/{BED_RESTART}
# the pair style again: restored from a restart (LAMMPS 20220106) it finds no contacts
pair_style      granular
comm_modify     vel yes
include         in.contact
thermo          {plan.steps.thermo}
include         {bed}/{BED_VARS}
# set up pairs and contact history before anything is written (write_restart right after
# read_restart crashed this LAMMPS)
run             0 post no
{setup_file_text()}"""


def tilt_text(plan: DeckPlan) -> str:
    """The tilt (t = 0): start-up shear, step counter reset, the restart at the tilt, the flow."""
    return f"""\
# -- 3. the tilt: t = 0 here; the step counter restarts at 0 and the state is saved
{start_shear_text(plan.scene.start_shear)}reset_timestep  0
write_restart   {RESTART_DIR}/chute.0.restart
include         in.flow
"""


def chute_text(plan: DeckPlan, bed: str | None = None) -> str:
    """``in.chute``: settling (``in.settle``, or the shared bed ``bed``), the tilt, the flow."""
    middle = bed_text(plan, bed) if bed else "include         in.settle\n"
    return header_text(plan) + "\n" + middle + "\n" + tilt_text(plan)


def resume_text(bed: str | None = None) -> str:
    """``in.resume``: continue a killed run from a restart file of the flow stage (``bed``: the
    shared bed's directory, whose ``bed.vars`` hold the base surface and floor; else this one's)."""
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
# base surface and floor height of the settled bed (written by in.settle)
include         {bed + "/" if bed else ""}{BED_VARS}
include         in.flow
"""


def deck_meta(plan: DeckPlan) -> dict[str, Any]:
    """The content of ``dem.json`` of a freshly written deck (docs/INTERFACES.md)."""
    sc, layout = plan.scene, plan.layout
    placed = np.asarray(layout.counts) * sphere_volume(sc.diameters)
    stress = plan.outputs.stress
    return {
        "scene": sc.name,
        "deck_key": deck_key(sc, plan.seed),
        "settle_key": settle_key(plan),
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


def settle_key(plan: DeckPlan) -> str:
    """Fingerprint of the settled bed a plan makes: its atoms, contact law and settling
    commands (not the scene's name, angle, duration or outputs). Plans with the same key
    settle into the same bed, which one settle job can make for all of them."""
    commands = [line for line in settle_text(plan).splitlines() if line.strip() and not line.startswith("#")]
    layout = plan.layout
    blob = hashlib.sha256()
    for array in (layout.types, layout.diameters, layout.positions, layout.velocities):
        blob.update(np.ascontiguousarray(array, dtype=float).tobytes())
    blob.update("\n".join(commands).encode())
    blob.update(contact_text(plan.law, plan.pairs, plan.dt).encode())
    return blob.hexdigest()[:16]


def write_settle_files(plan: DeckPlan, workdir: Path) -> None:
    """``data.init``, ``in.contact`` and ``in.settle`` of a plan into ``workdir``."""
    write_data(workdir / "data.init", plan.layout, plan.n_types, title=f"{plan.scene.name} seed {plan.seed}")
    (workdir / "in.contact").write_text(contact_text(plan.law, plan.pairs, plan.dt))
    (workdir / "in.settle").write_text(settle_text(plan))


def write_bed(plan: DeckPlan, beddir: str | Path) -> dict[str, Any]:
    """Write the settle-only deck of a shared bed into ``beddir`` (``lmp -in in.settle``
    writes ``bed.restart``, ``bed.vars`` and ``setup.txt``); returns ``bed.json``'s content."""
    beddir = Path(beddir)
    beddir.mkdir(parents=True, exist_ok=True)
    for name in (BED_RESTART, BED_VARS, BED_DUMP, SETUP_FILE, "log.lammps"):
        (beddir / name).unlink(missing_ok=True)
    write_settle_files(plan, beddir)
    meta = {"settle_key": settle_key(plan), "scene": plan.scene.name, "seed": plan.seed, "dt": plan.dt,
            "n_atoms": {"flowing": int(sum(plan.layout.counts)), "base": None}, "complete": False}
    (beddir / "bed.json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta


#: the files :func:`write_deck` writes, whose content (with ``dem.json``'s) is the deck's digest
DECK_FILES = ("data.init", "in.contact", "in.settle", "in.flow", "in.resume", "in.chute")


def write_deck(plan: DeckPlan, workdir: str | Path, bed: str | Path | None = None) -> DeckInfo:
    """Write a planned deck into ``workdir`` (created if missing; old outputs removed).

    A run directory that already holds this very deck (the same files and metadata: ``dem.json``'s
    ``deck_digest``) keeps its run, finished or killed: a workflow that rewrites the deck after an
    edit that leaves it unchanged (a comment in the scene file, the model's settings) does not
    throw hours of DEM away. Any other deck clears the directory's old outputs first.

    ``bed``: directory of a shared settled bed (:func:`write_bed` of a plan with the same
    :func:`settle_key`); the deck then starts from it instead of settling itself.
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    bed_rel = os.path.relpath(Path(bed).resolve(), workdir.resolve()) if bed is not None else None
    meta = deck_meta(plan)
    meta["bed"] = {"dir": bed_rel, "settle_key": meta["settle_key"]} if bed_rel else None
    staging = workdir / ".deck"
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir()
    write_settle_files(plan, staging)
    (staging / "in.flow").write_text(flow_text(plan))
    (staging / "in.resume").write_text(resume_text(bed_rel))
    (staging / "in.chute").write_text(chute_text(plan, bed_rel))
    meta["deck_digest"] = deck_digest(staging, meta)
    kept = _holds_deck(workdir, meta["deck_digest"])
    if not kept:
        for name in (DUMP_DIR, RESTART_DIR):
            shutil.rmtree(workdir / name, ignore_errors=True)
            (workdir / name).mkdir()
        for name in ("log.lammps", SETUP_FILE, FINISHED_FILE, BED_RESTART, BED_VARS, BED_DUMP, ATTEMPTS_FILE):
            (workdir / name).unlink(missing_ok=True)
    for name in DECK_FILES:   # the same bytes when kept (Snakemake removed the rule's output)
        (staging / name).replace(workdir / name)
    staging.rmdir()
    if kept:
        meta = read_meta(workdir)          # the run's state and its attempts stay this deck's
    else:
        write_meta(workdir, meta)
    sc, layout = plan.scene, plan.layout
    return DeckInfo(workdir=workdir, dt=plan.dt, collision_time=plan.collision_time, pairs=plan.pairs,
                    counts={s.name: int(n) for s, n in zip(sc.species, layout.counts)},
                    n_flowing=int(sum(layout.counts)), n_base_dropped=layout.n_base_dropped,
                    end_step=plan.steps.end, dump_steps=plan.steps.dump, restart_steps=plan.steps.restart,
                    dump_format=plan.outputs.dump_style, meta=meta, kept_run=kept)


def deck_digest(folder: Path, meta: dict[str, Any]) -> str:
    """Fingerprint of a written deck: its files' bytes and its ``dem.json`` as written (without
    the scene's ``deck_key``, which also covers what does not reach the deck, e.g. the seed
    list): two decks with the same digest run the same simulation."""
    blob = hashlib.sha256()
    for name in DECK_FILES:
        blob.update(name.encode() + b"\0" + (Path(folder) / name).read_bytes() + b"\0")
    fields = {k: v for k, v in meta.items() if k not in ("deck_key", "deck_digest")}
    blob.update(json.dumps(fields, sort_keys=True, default=str).encode())
    return blob.hexdigest()[:16]


def _holds_deck(workdir: Path, digest: str) -> bool:
    """Whether ``workdir``'s ``dem.json`` was written for the deck of this digest."""
    try:
        return read_meta(workdir).get("deck_digest") == digest
    except (OSError, ValueError):
        return False           # no or an unreadable dem.json: a new run directory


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
