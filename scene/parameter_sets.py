"""The parameter-set file format (``scene/parameters/*.yaml``, a calibration's ``parameters.yaml``):
one module reads and writes it.

A parameter set is a YAML mapping::

    name: calibrated            # how scenes name it (model.parameter_set)
    calibrated: true            # false: a placeholder, said so in every caption
    provenance: "..."           # where the values come from
    date: "2026-12-13 10:00 UTC"   # optional: when it was fitted
    values: {mu_s: ..., ...}    # every name of scene.PARAMETER_NAMES; optional ones
                                # (scene.OPTIONAL_PARAMETERS) default when absent
    fit: {...}                  # optional: scenes, seeds, angles used/rejected, sd, residuals

Parameter names (:data:`scene.PARAMETER_NAMES`): the ones the paper gives
(:data:`PAPER_PARAMETERS`: ``b`` and the Yennemadi constants) and the ones the workbench fits
from its own DEM (:data:`FITTED_PARAMETERS`).
"""

from __future__ import annotations

import datetime
import os
from pathlib import Path
from typing import Any, Mapping

import yaml

from .core import OPTIONAL_PARAMETERS, PARAMETER_NAMES, SceneError

#: Parameters as the paper gives them (never fitted here).
PAPER_PARAMETERS = ("b", "lambda1", "lambda2", "R1", "R2")
#: Parameters the calibration fits from the workbench's own DEM.
FITTED_PARAMETERS = tuple(p for p in PARAMETER_NAMES if p not in PAPER_PARAMETERS)
#: Top-level fields of a parameter-set file: required, then optional.
REQUIRED_FIELDS = ("name", "calibrated", "provenance", "values")
OPTIONAL_FIELDS = ("date", "fit")


def check_document(document: Any, origin: str) -> dict:
    """Refuse a parameter-set mapping that does not hold the format; returns it as a dict.

    Raises
    ------
    scene.SceneError
        Not a mapping, an unknown or (for ``values``) missing field, a value that is no number.
    """
    if not isinstance(document, Mapping):
        raise SceneError(origin, "parameter set", f"must be a mapping of {', '.join(REQUIRED_FIELDS)}, "
                         f"got {type(document).__name__}")
    unknown = [k for k in document if k not in REQUIRED_FIELDS + OPTIONAL_FIELDS]
    if unknown:
        raise SceneError(origin, str(unknown[0]), f"unknown field (a parameter set holds "
                         f"{', '.join(REQUIRED_FIELDS + OPTIONAL_FIELDS)})")
    values = document.get("values")
    if not isinstance(values, Mapping):
        raise SceneError(origin, "values", "missing or not a mapping of parameter values")
    missing = [p for p in PARAMETER_NAMES if p not in values]
    if missing:
        raise SceneError(origin, "values", f"parameter set lacks {', '.join(missing)}")
    for key, value in values.items():
        if key not in PARAMETER_NAMES and key not in OPTIONAL_PARAMETERS:
            raise SceneError(origin, f"values.{key}", "unknown parameter")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            try:
                float(value)        # "1e-3" as YAML 1.1 reads it is a number too
            except (TypeError, ValueError):
                raise SceneError(origin, f"values.{key}", f"{value!r} is not a number") from None
    return dict(document)


def read_parameter_set_file(path: str | Path) -> dict:
    """Read and check one parameter-set file (module doc); :class:`scene.SceneError` naming the field."""
    path = Path(path)
    try:
        with open(path) as fh:
            document = yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "parameter set"
        raise SceneError(str(path), where, f"not valid YAML ({getattr(exc, 'problem', None) or exc})") from None
    except OSError as exc:
        raise SceneError(str(path), "parameter set", f"cannot read: {exc.strerror}") from None
    return check_document(document if document is not None else {}, str(path))


def parameter_set_document(name: str, values: Mapping[str, float], provenance: str, calibrated: bool = True,
                           fit: Mapping | None = None, date: str | None = None) -> dict:
    """A parameter-set mapping in the file's field order; ``date`` defaults to now (UTC)."""
    document = {"name": name, "calibrated": bool(calibrated), "provenance": provenance,
                "date": date or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
                "values": {k: float(v) for k, v in values.items()}}
    if fit is not None:
        document["fit"] = dict(fit)
    return document


def write_parameter_set(path: str | Path, document: Mapping, header: str = "") -> None:
    """Check ``document`` and write it as YAML (``header``: comment lines on top), atomically."""
    path = Path(path)
    document = check_document(document, str(path))
    text = "".join(f"# {line}\n" for line in header.splitlines()) + yaml.safe_dump(document, sort_keys=False)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    tmp.replace(path)
