"""Defaults of scene fields, read from the schema (``scene.schema.yaml`` owns every default).

For code that needs a scene setting's default without a scene at hand, e.g. the analysis
command run on a DEM directory without ``--scene``.
"""

from __future__ import annotations

from typing import Any

from .schema import scene_schema  # the one reader of scene.schema.yaml (scene.yamlio: 1e-6 is a number)


def _with_properties(node: dict) -> dict:
    """The object schema of a node (the object branch of a ``oneOf``/``anyOf``, e.g. ``dem``)."""
    if "properties" in node:
        return node
    for key in ("oneOf", "anyOf"):
        for option in node.get(key, ()):
            if "properties" in option:
                return option
    raise KeyError("no properties")


def schema_default(field: str) -> Any:
    """Default of a dotted scene field, e.g. ``schema_default("dem.sampling.bin_width")`` -> 0.5.

    Raises
    ------
    KeyError
        The field is not in the schema or has no default.
    """
    node = scene_schema()
    try:
        for key in field.split("."):
            node = _with_properties(node)["properties"][key]
        return node["default"]
    except KeyError:
        raise KeyError(f"scene schema has no default for '{field}'") from None
