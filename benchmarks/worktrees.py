"""Git worktrees of other commits for the benchmarks that run or time two commits side by side
(``continuum_target.py``, ``continuum_speed.py``, ``same_behaviour.py``)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def worktree(ref: str, where: Path) -> Path:
    """A detached worktree of ``ref`` (a commit, branch or HEAD) under ``where``, named by its short
    hash (an existing one of that name is reused)."""
    sha = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", ref], check=True, capture_output=True,
                         text=True).stdout.strip()
    path = where / sha
    if not path.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(path), sha], check=True)
    return path


def remove(trees) -> None:
    """``git worktree remove --force`` each of ``trees`` (quietly; a missing one is no error)."""
    for tree in trees:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], capture_output=True)


def environment(tree: Path) -> dict:
    """The environment for a job of ``tree``: its own packages first on PYTHONPATH, no display."""
    return dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")
