"""The one YAML reader of the workbench: scene files, parameter sets, ``--set`` values and the
workflow's config files. A key given twice in one mapping is refused (naming both lines).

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
    """A YAML text that cannot be read; ``reason`` is one line, ``field`` the key it is about
    (``<file>`` for the file as a whole)."""

    def __init__(self, reason: str, field: str = "<file>"):
        self.reason, self.field = reason, field
        super().__init__(reason)


def _refuse_duplicate_keys(node: yaml.Node, path: str = "", seen_nodes: set | None = None) -> None:
    """Raise :class:`YamlError` naming a key given twice in one mapping and both its lines:
    YAML keeps the last value without a word, so a user's first value would silently vanish."""
    seen_nodes = set() if seen_nodes is None else seen_nodes
    if id(node) in seen_nodes:           # an alias: its node was checked where it was defined
        return
    seen_nodes.add(id(node))
    if isinstance(node, yaml.MappingNode):
        lines: dict[str, int] = {}
        for key_node, value_node in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            here = f"{path}.{key}" if path else str(key)
            if key is not None:
                line = key_node.start_mark.line + 1
                if key in lines:
                    raise YamlError(f"given twice, at lines {lines[key]} and {line}: keep one", field=here)
                lines[key] = line
            _refuse_duplicate_keys(value_node, here, seen_nodes)
    elif isinstance(node, yaml.SequenceNode):
        for k, item in enumerate(node.value):
            _refuse_duplicate_keys(item, f"{path}[{k}]", seen_nodes)


def _one_line(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"not valid YAML: {problem}{where}"


def parse_yaml(text: str) -> Any:
    """Parse YAML text with :class:`NumberLoader`; raises :class:`YamlError` with a one-line
    reason (malformed, or a key given twice in one mapping: ``field`` names it)."""
    loader = NumberLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _refuse_duplicate_keys(node)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise YamlError(_one_line(exc)) from None
    finally:
        loader.dispose()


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
