"""What every command line of the workbench shares: one-line refusals with exit code 2.

A user's mistake (a bad scene, a bad argument, an unusable output path) prints one line
``file: field: reason`` and exits with 2 before any work; an internal error keeps its
traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence

from .errors import SceneError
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
