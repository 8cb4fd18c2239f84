"""Where a benchmark's measurement lives: one dated JSON file under ``benchmarks/results/``.

The one owner of that file format; every script of ``benchmarks/`` records through it::

    import record
    ...
    record.add_arguments(parser)               # --no-record, --record-dir
    args = parser.parse_args(argv)
    with record.Recorder("continuum_target", args) as rec:
        print(...)                             # printed lines are kept in the record too
        rec.figures["median_s"] = 28.8        # the figures the script measured
        rec.machine["ns_per_atom_step"] = 96   # the machine's speed, where the script measures one

On a normal exit with at least one figure, the recorder writes
``benchmarks/results/<YYYY-MM-DD>-<name>.json`` (``-2``, ``-3``, ... when that day's file exists)::

    {"benchmark": name, "date": ISO UTC time, "command": the command line,
     "commit": git HEAD (with "dirty": true when the tree has changes),
     "machine": {"host", "cpus", "load_average", ... what the script adds},
     "figures": {...}, "printed": [the lines the script printed], "source": "measured"}

A script that measured nothing (no figures: a missing peer, a failure) writes no file.
``--no-record`` writes nothing; ``--record-dir DIR`` or the environment variable
``SEGBENCH_BENCHMARK_RESULTS`` writes elsewhere (tests use one of them, so that they never add files to
``benchmarks/results/``). Files transcribed from older notes carry ``"source": "transcribed ..."``.
"""

from __future__ import annotations

import datetime as _dt
import io
import json
import os
import platform
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: where records go unless --record-dir or SEGBENCH_BENCHMARK_RESULTS says otherwise
RESULTS = ROOT / "benchmarks" / "results"
ENV = "SEGBENCH_BENCHMARK_RESULTS"


def add_arguments(parser) -> None:
    """The two record options every benchmark script takes."""
    parser.add_argument("--no-record", action="store_true",
                        help="do not write the result to benchmarks/results/ (tests)")
    parser.add_argument("--record-dir", default=None, metavar="DIR",
                        help=f"write the result file here instead of benchmarks/results/ (also: ${ENV})")
    parser.add_argument("--note", default="", metavar="TEXT",
                        help="how the measurement was made, kept in the record (e.g. what else the machine ran)")


def results_dir(explicit: str | os.PathLike | None = None) -> Path:
    """The folder records go to: ``explicit``, else $SEGBENCH_BENCHMARK_RESULTS, else benchmarks/results."""
    if explicit:
        return Path(explicit)
    if os.environ.get(ENV):
        return Path(os.environ[ENV])
    return RESULTS


def git_commit() -> dict:
    """HEAD of the repository and whether the working tree differs from it."""
    def git(*args):
        return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)
    head = git("rev-parse", "HEAD")
    if head.returncode != 0:
        return {"commit": None, "dirty": None}
    dirty = git("status", "--porcelain", "--untracked-files=no").stdout.strip() != ""
    return {"commit": head.stdout.strip(), "dirty": dirty}


def load_average() -> str:
    """The 1-, 5- and 15-minute load averages (``uptime``'s), for the record of a shared machine."""
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def machine() -> dict:
    """What is known of the machine without measuring: host, cores, load average."""
    try:
        load = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        load = None
    return {"host": platform.node(), "cpus": os.cpu_count(), "python": platform.python_version(),
            "load_average": load}


def path_for(name: str, when: _dt.datetime, folder: Path) -> Path:
    """``<folder>/<YYYY-MM-DD>-<name>.json``, or with ``-2``, ``-3``, ... when that file exists."""
    stem = f"{when:%Y-%m-%d}-{name}"
    path = folder / f"{stem}.json"
    k = 2
    while path.exists():
        path = folder / f"{stem}-{k}.json"
        k += 1
    return path


def write(record: dict, folder: Path) -> Path:
    """Write one record (a dict with at least ``benchmark`` and ``date``) as its dated file."""
    folder.mkdir(parents=True, exist_ok=True)
    when = _dt.datetime.fromisoformat(record["date"].replace("Z", "+00:00"))
    path = path_for(record["benchmark"], when, folder)
    path.write_text(json.dumps(record, indent=1, default=_plain) + "\n")
    return path


def read(path: str | os.PathLike) -> dict:
    return json.loads(Path(path).read_text())


def latest(name: str, folder: str | os.PathLike | None = None) -> dict | None:
    """The newest record of benchmark ``name`` (by its date field), or None."""
    found = [read(p) for p in results_dir(folder).glob(f"*-{name}*.json")]
    found = [r for r in found if r.get("benchmark") == name]
    return max(found, key=lambda r: r["date"]) if found else None


def _plain(value):
    """numpy scalars and paths as JSON values."""
    if hasattr(value, "item"):
        return value.item()
    return str(value)


class _Tee(io.TextIOBase):
    def __init__(self, stream):
        self.stream, self.buffer_text = stream, io.StringIO()

    def write(self, text):
        self.buffer_text.write(text)
        return self.stream.write(text)

    def flush(self):
        self.stream.flush()


class Recorder:
    """Context manager: keeps what the script prints, writes the record on a normal exit."""

    def __init__(self, name: str, args=None, argv: list[str] | None = None):
        self.name = name
        self.enabled = not getattr(args, "no_record", False)
        self.folder = results_dir(getattr(args, "record_dir", None))
        self.note = getattr(args, "note", "") or ""
        self.argv = list(sys.argv if argv is None else argv)
        self.figures: dict = {}
        self.machine: dict = {}
        self.path: Path | None = None
        self._tee = None

    def __enter__(self):
        self.started = _dt.datetime.now(_dt.timezone.utc)
        self._machine_before = machine()      # the load average before the measurement
        self._tee = _Tee(sys.stdout)
        sys.stdout = self._tee
        return self

    def __exit__(self, exc_type, exc, tb):
        sys.stdout = self._tee.stream
        clean = exc_type is None or (exc_type is SystemExit and exc.code in (None, 0))
        if self.enabled and clean and self.figures:
            self.path = write(self.record(), self.folder)
            print(f"recorded: {self._shown(self.path)}")
        return False

    def record(self) -> dict:
        argv = [Path(self.argv[0]).as_posix() if self.argv else ""] + self.argv[1:]
        if argv[0].startswith(str(ROOT)):
            argv[0] = os.path.relpath(argv[0], ROOT)
        printed = self._tee.buffer_text.getvalue().splitlines() if self._tee else []
        return {"benchmark": self.name, "date": self.started.isoformat(timespec="seconds"),
                "command": "python3 " + shlex.join(argv), **git_commit(),
                "machine": {**self._machine_before, **self.machine}, "figures": self.figures,
                "printed": printed, "source": "measured", **({"note": self.note} if self.note else {})}

    @staticmethod
    def _shown(path: Path) -> str:
        try:
            return str(path.resolve().relative_to(ROOT))
        except ValueError:
            return str(path)
