"""The one YAML reader of the workbench: scene files, parameter sets and ``--set`` values.

PyYAML follows YAML 1.1, where a float needs a dot (``1.0e-6``): ``1e-6`` or ``2e4`` come
back as strings and a schema then refuses them as "not of type number". This loader reads
them as the numbers every user means (as YAML 1.2 does).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml


class NumberLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """``yaml.SafeLoader`` (libyaml's when present: the same results, faster) that also reads
    ``1e-6``, ``2E4``, ``-3e+2`` as floats."""


NumberLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+
                  |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?)$""", re.X),
    list("-+0123456789."),
)


class YamlError(ValueError):
    """A YAML text that cannot be read; ``reason`` is one line."""

    def __init__(self, reason: str):
        self.reason = reason
        super().__init__(reason)


def _one_line(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"not valid YAML: {problem}{where}"


def parse_yaml(text: str) -> Any:
    """Parse YAML text with :class:`NumberLoader`; raises :class:`YamlError` with a one-line reason."""
    try:
        return yaml.load(text, Loader=NumberLoader)
    except yaml.YAMLError as exc:
        raise YamlError(_one_line(exc)) from None


def read_text(path: str | Path) -> str:
    """A YAML file's text; raises :class:`YamlError` with a one-line reason (unreadable, not text)."""
    try:
        return Path(path).read_text()
    except UnicodeDecodeError:
        raise YamlError("cannot read: not a text file") from None
    except OSError as exc:
        raise YamlError(f"cannot read: {exc.strerror or exc}") from None


def read_yaml(path: str | Path) -> Any:
    """Read a YAML file with :class:`NumberLoader`; raises :class:`YamlError` (unreadable or malformed)."""
    return parse_yaml(read_text(path))
