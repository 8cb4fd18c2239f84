"""Run (or resume) one DEM seed; LAMMPS's thermo output goes to the rule log as it runs.

The rule's resources say how: ``tasks`` MPI ranks started by ``mpi`` (``mpirun`` locally,
``srun`` inside a SLURM allocation; empty for one rank). Every attempt (a job killed at its
wall-time limit and retried is several) is recorded in ``attempts.json`` of the run directory
with its wall time (to SLURM's SIGTERM at the limit, else to its last output line), so
``complete.json`` carries the cost of all.
"""

import json
import os
import signal
import sys
import time
from pathlib import Path

from lammps_inputs import LammpsError, read_meta, restart_files, run_deck
from lammps_inputs.deck import ATTEMPTS_FILE

log = open(snakemake.log[0], "a", buffering=1)
sys.stderr = log

#: seconds between updates of the running attempt's record
HEARTBEAT_S = 10.0

class AttemptRecord:
    """Echo of LAMMPS's output that keeps this attempt's entry in ``attempts.json`` current."""

    def __init__(self, workdir: Path, stream, entry: dict):
        self.path, self.stream, self.entry = workdir / ATTEMPTS_FILE, stream, entry
        # the deck rule removes the attempts of a run directory it rebuilds for another deck
        previous = json.loads(self.path.read_text()) if self.path.is_file() else []
        self.attempts = previous + [entry]
        self.start = self.last_save = time.time()
        self.save()

    def save(self):
        self.entry["wall_time_s"] = round(time.time() - self.start, 3)
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps(self.attempts, indent=1))
        tmp.replace(self.path)
        self.last_save = time.time()

    def write(self, text):
        self.stream.write(text)
        if time.time() - self.last_save > HEARTBEAT_S:
            self.save()

    def flush(self):
        self.stream.flush()


def write_complete(workdir: Path, attempts: list, ranks: int, mpi: str | None) -> None:
    """``complete.json``: dem.json with the cost of the attempts that made the run (the last
    finished it)."""
    meta = read_meta(workdir)
    meta["wall_time_s_this_attempt"] = attempts[-1]["wall_time_s"]
    meta["wall_time_s_all_attempts"] = round(sum(a["wall_time_s"] for a in attempts), 3)
    meta["attempts"] = attempts
    meta["ranks"] = ranks
    meta["mpi"] = mpi or ""
    Path(snakemake.output.complete).write_text(json.dumps(meta, indent=1))


workdir = Path(snakemake.input.deck).parent
ranks = int(snakemake.resources.tasks)
mpi = getattr(snakemake.resources, "mpi", "") or None
if read_meta(workdir).get("complete"):
    # LAMMPS finished this very deck before (the deck rule kept the run, or an earlier attempt
    # ended after LAMMPS did): run_deck runs nothing and this attempt only completes the record
    print(f"{workdir}: LAMMPS finished this deck before: its run is reused", file=log)
restarts = list(restart_files(workdir))
record = AttemptRecord(workdir, log, {
    "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    "slurm_job_id": os.environ.get("SLURM_JOB_ID"),
    "ranks": ranks,
    "mpi": mpi or "",
    "newest_restart_step": restarts[-1] if restarts else None,
    "finished": False,
})

def on_term(signum, _frame):
    """SLURM at the time limit (or a cancel): the attempt's record gets its cost, then exit."""
    record.entry["ended_by"] = signal.Signals(signum).name
    record.save()
    raise SystemExit(128 + signum)

signal.signal(signal.SIGTERM, on_term)
try:
    result = run_deck(workdir, ranks=ranks, lmp=snakemake.params.lmp, out=record, mpi=mpi)
except LammpsError as exc:
    record.save()
    print(f"LAMMPS failed: {exc}", file=log)
    raise SystemExit(1)
record.entry["finished"] = True
record.entry["resumed_from"] = result.resumed_from
record.save()
write_complete(workdir, record.attempts, ranks, mpi)
