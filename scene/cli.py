"""What every command line of the workbench shares: one-line refusals with exit code 2.

A user's mistake (a bad scene, a bad argument, an unusable output path) prints one line
``file: field: reason`` and exits with 2 before any work; an internal error keeps its
traceback.
"""

from __future__ import annotations

import argparse
import gc
import sys
from typing import Callable, Sequence

from .core import SceneError
from .outputs import COMMAND_LINE

#: exit code of a refused input
BAD_INPUT = 2


class ArgumentParser(argparse.ArgumentParser):
    """``argparse.ArgumentParser`` whose usage errors raise :class:`SceneError` (one line, no usage dump)."""

    def error(self, message: str):
        field, _, reason = message.partition(": ")
        if message.startswith("argument ") and reason:
            raise SceneError(COMMAND_LINE, field.removeprefix("argument "), reason)
        raise SceneError(COMMAND_LINE, self.prog, message)


def refuse(message: str) -> int:
    """Print a refusal on one line (stderr) and return :data:`BAD_INPUT`."""
    print(f"error: {' '.join(str(message).split())}", file=sys.stderr)
    return BAD_INPUT


def guarded(body: Callable[[], int], refusals: Sequence[type[BaseException]] = ()) -> int:
    """Run a command's ``body``; a :class:`SceneError` (or one of ``refusals``) becomes one line and 2."""
    try:
        return body()
    except (SceneError, *refusals) as exc:
        return refuse(str(exc))


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got '{text}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got '{text}'") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def freeze_imports() -> None:
    """Take every object alive now out of the cyclic garbage collector's passes (``gc.freeze``).

    A job or command calls it once its imports are done. The objects of numpy, scipy, pandas
    and matplotlib (some 130 000 the collector tracks) live until the process exits, yet
    every full collection traverses them again: those a figure's thousands of artists
    trigger, and the ones at interpreter exit. Objects made later are collected as before.

    The collector is enabled again here: a job script disables it before its first import
    (``gc.disable()``), since the collections the imports themselves trigger walk the same
    growing heap again and again (the 13 model jobs' imports 7.7-9.1 s of CPU instead of
    9.0-10.5 s: ``benchmarks/continuum_target.py --against 5eb8414``, README).
    """
    gc.freeze()
    gc.enable()
