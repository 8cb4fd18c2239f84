"""Run a deck written by :func:`lammps_inputs.build_deck` with Debian's LAMMPS.

A fresh run executes ``in.chute``; if restart files of the flow stage exist, the run resumes
from the newest one through ``in.resume``. LAMMPS's screen output is streamed (thermo lines
carry the step and the time since the tilt) and its own ``ERROR`` line becomes a
:class:`LammpsError`. ``dem.json`` is marked complete only when LAMMPS reached the last step
and exited cleanly; a failed run leaves ``complete: false`` with the error in ``dem.json``.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import TextIO

from scene.dump import DUMP_DIR, FINISHED_FILE

from .deck import ATTEMPTS_FILE, BED_RESTART, RESTART_DIR, SETUP_FILE, read_meta, write_meta

RESTART_RE = re.compile(r"chute\.(\d+)\.restart$")
LOOP_RE = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
#: restart files kept besides the one at the tilt (older ones are deleted while running)
KEEP_RESTARTS = 2


class LammpsError(RuntimeError):
    """LAMMPS failed; ``lammps_message`` is LAMMPS's own ERROR line."""

    def __init__(self, lammps_message: str, workdir: Path, returncode: int | None = None):
        self.lammps_message, self.workdir, self.returncode = lammps_message, workdir, returncode
        super().__init__(f"LAMMPS failed in {workdir}: {lammps_message}")


@dataclasses.dataclass(frozen=True)
class Loop:
    """One ``run`` of LAMMPS as it reported it."""

    seconds: float
    procs: int
    steps: int
    atoms: int

    @property
    def ns_per_atom_step(self) -> float:
        """Wall time per atom and step, nanoseconds."""
        return 1e9 * self.seconds / max(1, self.steps * self.atoms)


@dataclasses.dataclass(frozen=True)
class RunResult:
    workdir: Path
    complete: bool
    resumed_from: int | None        # restart step the run started from (None: from scratch)
    end_step: int
    wall_seconds: float
    loops: tuple[Loop, ...]         # every LAMMPS run of this invocation, in order


def restart_files(workdir: str | Path) -> dict[int, Path]:
    """Restart files of a run directory by step."""
    out = {}
    for p in (Path(workdir) / RESTART_DIR).glob("chute.*.restart"):
        m = RESTART_RE.search(p.name)
        if m:
            out[int(m.group(1))] = p
    return dict(sorted(out.items()))


def prune_restarts(workdir: str | Path, keep: int = KEEP_RESTARTS) -> None:
    """Delete all but the newest ``keep`` restart files (the one at the tilt is kept)."""
    files = restart_files(workdir)
    for step in [s for s in files if s != 0][:-keep]:
        files[step].unlink(missing_ok=True)


#: what a run leaves in its directory beside the deck (its start, its frames, its end)
RUN_TRACES = ("log.lammps", SETUP_FILE, FINISHED_FILE, DUMP_DIR, RESTART_DIR, ATTEMPTS_FILE, "complete.json")


def run_state(workdir: str | Path) -> str | None:
    """What a run directory holds of a run: ``"finished"`` (``dem.json`` says complete),
    ``"started"`` (LAMMPS wrote into it: its log, a frame, a restart, the end marker) or None
    (no deck, or a deck that never ran). The deck generator rebuilds only the last."""
    workdir = Path(workdir)
    try:
        if json.loads((workdir / "dem.json").read_text()).get("complete"):
            return "finished"
    except (OSError, ValueError, AttributeError):
        pass
    for name in RUN_TRACES:
        path = workdir / name
        if path.is_file() or (path.is_dir() and any(path.iterdir())):
            return "started"
    return None


def read_setup(workdir: str | Path) -> dict[str, float]:
    """``setup.txt`` written by LAMMPS at the tilt: ``key value`` lines."""
    out = {}
    for line in (Path(workdir) / SETUP_FILE).read_text().splitlines():
        key, _, value = line.partition(" ")
        if key:
            out[key] = float(value)
    return out


def not_settled_message(workdir: str | Path, setup: dict[str, float], dt: float) -> str | None:
    """Why the layer of a run (or bed) in ``workdir`` is not settled, or None if it is."""
    if setup.get("settled", 0.0) >= 0.5:
        return None
    return (f"{Path(workdir).name}: the layer did not settle before the tilt: mean kinetic energy per flowing sphere "
            f"{setup.get('settle_ke_per_particle', float('nan')):.3g} m_s g d_s, "
            f"{int(setup.get('n_below_surface', 0))} flowing spheres below the base surface, after "
            f"{setup.get('settle_steps', 0) * dt:.4g} time units (dem.settle.max_time, dem.settle.ke_per_particle)")


def settle_record(setup: dict[str, float], dt: float) -> dict:
    """``dem.json`` ``settle``: the settling of the run as LAMMPS wrote it (heights above the base surface)."""
    record = {k: setup[k] for k in ("settle_steps", "settle_ke_per_particle", "lowest_flowing_y") if k in setup}
    record["settled"] = bool(setup["settled"])
    record["lowest_flowing_y"] -= setup["base_surface_y"]
    record["settle_time"] = setup["settle_steps"] * dt
    for key in ("pour_steps", "n_below_surface"):
        if key in setup:
            record[key] = setup[key]
    return record


def check_bed(workdir: Path, meta: dict) -> None:
    """A run that starts from a shared bed needs that bed settled, complete and made by the
    same settling (``settle_key``); raises :class:`LammpsError` naming what is wrong."""
    bed = meta.get("bed")
    if not bed:
        return
    beddir = (workdir / bed["dir"]).resolve()
    try:
        bed_meta = json.loads((beddir / "bed.json").read_text())
    except (OSError, ValueError) as exc:
        raise LammpsError(f"the settled bed {beddir} cannot be read: {exc}", workdir) from None
    if not bed_meta.get("complete") or not (beddir / BED_RESTART).is_file():
        raise LammpsError(f"the settled bed {beddir} is not complete (run its in.settle first)", workdir)
    if bed_meta.get("settle_key") != bed["settle_key"]:
        raise LammpsError(f"the settled bed {beddir} was made by another settling (settle_key "
                          f"{bed_meta.get('settle_key')}, this deck's {bed['settle_key']})", workdir)


def run_bed(beddir: str | Path, lmp: str = "lmp", out: TextIO | None = None) -> dict:
    """Settle a shared bed written by :func:`lammps_inputs.deck.write_bed` (one rank).

    Returns
    -------
    dict
        ``bed.json`` as updated (``complete``, ``settle``, ``wall_time_s``).

    Raises
    ------
    LammpsError
        LAMMPS failed, or the layer did not settle within ``dem.settle.max_time`` (the message
        says so, with the kinetic energy and the spheres below the base surface).
    """
    beddir = Path(beddir).resolve()
    meta = json.loads((beddir / "bed.json").read_text())
    if meta.get("complete") and (beddir / BED_RESTART).is_file():
        return meta
    start = time.time()
    rc, error, _ = stream_lammps(lammps_command("in.settle", 1, lmp), beddir, out)
    setup = read_setup(beddir) if (beddir / SETUP_FILE).is_file() else {}
    message = not_settled_message(beddir, setup, meta["dt"]) if setup else None
    if rc != 0 or message or not (beddir / BED_RESTART).is_file():
        message = message or error or f"LAMMPS exited with code {rc}"
        meta.update(complete=False, error=message)
        (beddir / "bed.json").write_text(json.dumps(meta, indent=2) + "\n")
        raise LammpsError(message, beddir, rc)
    meta.pop("error", None)
    meta.update(complete=True, base_surface_y=setup["base_surface_y"], settle=settle_record(setup, meta["dt"]),
                wall_time_s=round(time.time() - start, 3))
    meta["n_atoms"]["base"] = int(setup["n_base"])
    (beddir / "bed.json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta


#: launchers whose task-count option is ``-n`` (SLURM's); every other launcher gets ``-np``
SRUN_LAUNCHERS = ("srun",)


def is_open_mpi(launcher: str) -> bool:
    """True if ``launcher`` (a program name or path) is Open MPI's ``mpirun``/``mpiexec``.

    Debian links ``mpirun`` and ``mpiexec`` through the alternatives system to Open MPI's
    ``orterun`` (``prterun`` from Open MPI 5); MPICH's ``mpiexec.hydra`` is not Open MPI.
    """
    path = shutil.which(launcher)
    real = os.path.basename(os.path.realpath(path)) if path else os.path.basename(launcher)
    return real in ("orterun", "prterun") or real.endswith(".openmpi")


def mpi_launch_prefix(ranks: int, mpi: str | None = None) -> list[str]:
    """The command words that start ``ranks`` MPI processes of the program that follows them.

    Parameters
    ----------
    ranks : int
        MPI processes.
    mpi : str, optional
        The launcher, as a Snakemake rule's ``resources.mpi`` names it (the SLURM profile sets
        ``srun``, which inside an allocation starts the job's tasks; the local default is
        ``mpirun``), possibly with its own options (``"srun --mpi=pmix"``). None or empty: no
        launcher for one rank, ``mpirun`` for more.

    Returns
    -------
    list of str
        Empty for one rank without a launcher; else the launcher, its task-count option (``-n``
        for ``srun``, ``-np`` otherwise) and, for Open MPI's ``mpirun`` started by root (as in
        a container), ``--allow-run-as-root``, which Open MPI demands of root and other MPIs reject.
    """
    words = shlex.split(mpi or "")
    if not words:
        if ranks <= 1:
            return []
        words = ["mpirun"]
    if os.path.basename(words[0]) in SRUN_LAUNCHERS:
        return [*words, "-n", str(ranks)]
    root_flag = ["--allow-run-as-root"] if os.geteuid() == 0 and is_open_mpi(words[0]) else []
    return [*words, *root_flag, "-np", str(ranks)]


def lammps_command(deck: str, ranks: int, lmp: str, variables: dict[str, str] | None = None,
                   mpi: str | None = None) -> list[str]:
    """The command line that runs ``deck`` on ``ranks`` MPI processes (see :func:`mpi_launch_prefix`)."""
    cmd = [lmp, "-in", deck, "-log", "none", "-nocite"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    return mpi_launch_prefix(ranks, mpi) + cmd


def stream_lammps(cmd: list[str], cwd: Path, out: TextIO | None = None,
                  on_line=None) -> tuple[int, str | None, list[Loop]]:
    """Run ``cmd``, echo its output to ``out`` and return (exit code, first ERROR line, loops)."""
    out = sys.stdout if out is None else out
    error, loops = None, []
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            bufsize=1, env={**os.environ, "OMP_NUM_THREADS": "1"})
    try:
        for line in proc.stdout:
            out.write(line)
            out.flush()      # a rule log shows progress (the thermo lines carry the time) at once
            stripped = line.strip()
            if error is None and stripped.startswith("ERROR"):
                error = stripped
            m = LOOP_RE.search(line)
            if m:
                loops.append(Loop(float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))))
            if on_line is not None:
                on_line(line)
    finally:
        rc = proc.wait()
    return rc, error, loops


def run_deck(workdir: str | Path, ranks: int | None = None, lmp: str = "lmp",
             out: TextIO | None = None, mpi: str | None = None) -> RunResult:
    """Run (or resume) the deck in ``workdir``.

    Parameters
    ----------
    workdir : path
        A directory written by :func:`lammps_inputs.build_deck`.
    ranks : int, optional
        MPI ranks; 1 runs ``lmp`` directly, more go through the launcher ``mpi``. None: the deck's
        choice (``mpi_ranks`` in dem.json: the scene's ``dem.mpi_ranks``, or for 0 one rank
        below 5000 atoms and up to two above, docs/dem.md).
    lmp : str
        LAMMPS executable.
    out : text stream, optional
        Where LAMMPS's screen output is echoed (default: stdout).
    mpi : str, optional
        MPI launcher (``srun`` inside a SLURM allocation, ``mpirun`` locally, with options if
        needed); None: ``mpirun`` for more than one rank. See :func:`mpi_launch_prefix`.

    Returns
    -------
    RunResult

    Raises
    ------
    LammpsError
        LAMMPS exited with an error (lost atoms, a blow-up, a bad restart ...); carries
        LAMMPS's ERROR line. ``dem.json`` then says ``complete: false`` and holds the error.
    """
    workdir = Path(workdir).resolve()
    meta = read_meta(workdir)
    end_step = int(meta["end_step"])
    ranks = int(meta.get("mpi_ranks", 1)) if ranks is None else int(ranks)
    start = time.time()
    if meta.get("complete"):
        return RunResult(workdir, True, None, end_step, 0.0, ())
    (workdir / FINISHED_FILE).unlink(missing_ok=True)
    meta.pop("error", None)
    check_bed(workdir, meta)
    restarts = restart_files(workdir)
    # the restart at the tilt exists only once settling ended (setup.txt is written before it)
    resumable = list(restarts) if (workdir / SETUP_FILE).is_file() else []
    resumed_from = None
    counter = {"lines": 0}

    def prune(_line):
        counter["lines"] += 1
        if counter["lines"] % 20 == 0:
            prune_restarts(workdir)

    rc, error, loops = 1, None, []
    # the newest restart first; if it cannot be read (killed while writing), the one before
    for step in reversed(resumable[-2:]):
        print(f"lammps_inputs: resuming {workdir.name} from {restarts[step].name} (step {step} of {end_step})",
              file=out or sys.stdout, flush=True)
        rc, error, loops = stream_lammps(
            lammps_command("in.resume", ranks, lmp, {"restart": f"{RESTART_DIR}/{restarts[step].name}"}, mpi),
            workdir, out, prune)
        resumed_from = step
        if rc == 0 or not (error and "restart" in error.lower() and not loops):
            break
    if resumed_from is None:
        (workdir / "log.lammps").unlink(missing_ok=True)
        (workdir / SETUP_FILE).unlink(missing_ok=True)
        rc, error, loops = stream_lammps(lammps_command("in.chute", ranks, lmp, mpi=mpi), workdir, out, prune)
    prune_restarts(workdir)

    finished = workdir / FINISHED_FILE
    done_step = None
    if finished.is_file():
        done_step = int(finished.read_text().split()[2])
    setup = read_setup(workdir) if (workdir / SETUP_FILE).is_file() else {}
    unsettled = not_settled_message(workdir, setup, float(meta["dt"])) if setup else None
    if rc != 0 or done_step != end_step or unsettled:
        message = unsettled or error or (f"LAMMPS exited with code {rc}" if rc != 0 else
                            f"LAMMPS stopped at step {done_step}, not at the last step {end_step}")
        meta.update(complete=False, error=message)
        write_meta(workdir, meta)
        raise LammpsError(message, workdir, rc)

    meta["base_surface_y"] = setup["base_surface_y"]
    meta["n_atoms"]["base"] = int(setup["n_base"])
    if int(setup["n_flowing"]) != meta["n_atoms"]["flowing"]:
        message = f"LAMMPS holds {int(setup['n_flowing'])} flowing atoms, the deck placed {meta['n_atoms']['flowing']}"
        meta.update(complete=False, error=message)
        write_meta(workdir, meta)
        raise LammpsError(message, workdir, rc)
    meta["settle"] = settle_record(setup, float(meta["dt"]))
    meta["complete"] = True
    write_meta(workdir, meta)
    return RunResult(workdir, True, resumed_from, end_step, time.time() - start, tuple(loops))
