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

import copy
import dataclasses
import datetime
import functools
import math
import os
from pathlib import Path
from typing import Any, Mapping

import yaml

from .errors import SceneError
from .yamlio import YamlError, parse_yaml, read_text

PARAMETER_DIR = Path(__file__).with_name("parameters")

#: Model parameters every parameter set must provide.
PARAMETER_NAMES = (
    "mu_s", "mu_m", "I0", "phi_max", "beta", "a", "c", "b",
    "lambda1", "lambda2", "R1", "R2",
)
#: Optional model parameters and their value when a parameter set lacks them.
#: chi_phi: composition dependence of phi_max (model.phi_composition, beyond the paper)
OPTIONAL_PARAMETERS = {"chi_phi": 0.0}
#: Every parameter a set or a scene may give.
ALL_PARAMETERS = PARAMETER_NAMES + tuple(OPTIONAL_PARAMETERS)

#: Parameters as the paper gives them (never fitted here).
PAPER_PARAMETERS = ("b", "lambda1", "lambda2", "R1", "R2")
#: Parameters the calibration fits from the workbench's own DEM.
FITTED_PARAMETERS = tuple(p for p in PARAMETER_NAMES if p not in PAPER_PARAMETERS)
#: The ``fit`` blocks of a parameter-set file and the parameters each determines, in the order
#: of its ``correlation`` matrix (the calibration writes them, the model's band reads them).
FIT_BLOCKS = {"mu_of_I": ("mu_s", "mu_m", "I0"), "phi_of_I": ("phi_max", "beta"),
              "pressure_ratio": ("a",), "drag": ("c",)}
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
        raise SceneError(origin, "<top>", f"must be a mapping with 'values' (and {', '.join(REQUIRED_FIELDS[:-1])}), "
                         f"got a {type(document).__name__}")
    unknown = [k for k in document if k not in REQUIRED_FIELDS + OPTIONAL_FIELDS]
    if unknown:
        raise SceneError(origin, str(unknown[0]), f"unknown field (a parameter set holds "
                         f"{', '.join(REQUIRED_FIELDS + OPTIONAL_FIELDS)})")
    values = document.get("values")
    if not isinstance(values, Mapping):
        raise SceneError(origin, "values", f"must map parameter names to numbers, got {values!r}")
    missing = [p for p in PARAMETER_NAMES if p not in values]
    if missing:
        raise SceneError(origin, "values", f"parameter set lacks {', '.join(missing)}")
    for key, value in values.items():
        if key not in PARAMETER_NAMES and key not in OPTIONAL_PARAMETERS:
            raise SceneError(origin, f"values.{key}", "unknown parameter")
        try:
            number = None if isinstance(value, bool) else float(value)   # "1e-3" as YAML 1.1 reads it too
        except (TypeError, ValueError):
            number = None
        if number is None or not math.isfinite(number):
            raise SceneError(origin, f"values.{key}", f"must be a finite number, got {value!r}")
    return dict(document)


def read_parameter_set_file(path: str | Path, copy_document: bool = True) -> dict:
    """Read and check one parameter-set file (module doc); :class:`scene.SceneError` naming the field.

    A text already read and checked is not parsed again (the cache is keyed by the file's
    path and whole text, so an edited file is always read anew): building the workflow's DAG
    resolves ~150 cases, each naming the same 32 kB set, and its parsing was 40 % of that. The
    caller gets its own copy unless ``copy_document`` is False (a reader that does not change
    it: copying the fit block costs ~5 ms).
    """
    path = str(path)
    try:
        text = read_text(path)
    except YamlError as exc:
        raise SceneError(path, "<file>", exc.reason) from None
    document = _checked_document(path, text)
    return copy.deepcopy(document) if copy_document else document


@functools.lru_cache(maxsize=16)
def _checked_document(path: str, text: str) -> dict:
    """The checked document of a parameter-set text (``path`` names it in errors)."""
    try:
        document = parse_yaml(text)    # the workbench's one YAML reader: 1e-6 is a number
    except YamlError as exc:
        raise SceneError(path, exc.field, exc.reason) from None
    return check_document(document if document is not None else {}, path)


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


@dataclasses.dataclass(frozen=True)
class ParameterSet:
    """Model constants with where they came from."""

    name: str
    calibrated: bool
    provenance: str
    values: Mapping[str, float]
    overridden: tuple[str, ...] = ()

    def describe(self) -> str:
        state = "calibrated" if self.calibrated else "UNCALIBRATED"
        extra = f"; overridden by the scene: {', '.join(self.overridden)}" if self.overridden else ""
        return f"parameter set '{self.name}' ({state}){extra}"


def parameter_set_file(name_or_path: str, base_dir: Path | None = None) -> Path | None:
    """The file of a parameter set named (``scene/parameters/NAME.yaml``) or given by path
    (as is, or relative to ``base_dir``); None if there is none."""
    path = Path(name_or_path)
    candidates = [path]
    if base_dir is not None and not path.is_absolute():
        candidates.append(Path(base_dir) / path)
    candidates.append(PARAMETER_DIR / f"{name_or_path}.yaml")
    return next((c for c in candidates if c.is_file()), None)


def load_parameter_set(name_or_path: str, origin: str, base_dir: Path | None = None) -> ParameterSet:
    """Read a parameter set by name (``scene/parameters/NAME.yaml``) or by path.

    Raises :class:`SceneError` naming the set's file and field (malformed YAML, not a mapping,
    a missing or non-numeric value).
    """
    cand = parameter_set_file(name_or_path, base_dir)
    if cand is not None:
        raw = read_parameter_set_file(cand, copy_document=False)   # read here, not changed
        return ParameterSet(
            name=str(raw.get("name", cand.stem)),
            calibrated=bool(raw.get("calibrated", False)),
            provenance=str(raw.get("provenance", "")).strip(),
            values=parameter_values(raw["values"], str(cand), "values"),
        )
    folder = next((c for c in (Path(name_or_path), *([Path(base_dir) / name_or_path] if base_dir else []))
                   if c.is_dir()), None)
    if folder is not None:
        raise SceneError(origin, "model.parameter_set", f"'{folder}' is a folder, not a parameter set file")
    raise SceneError(origin, "model.parameter_set", f"no parameter set '{name_or_path}' (looked in {PARAMETER_DIR})")


def parameter_values(values: Mapping[str, Any], origin: str = "<parameters>", field: str = "values") -> dict[str, float]:
    """Required parameters as given, optional ones defaulted (:data:`OPTIONAL_PARAMETERS`)."""
    unknown = sorted(k for k in values if k not in ALL_PARAMETERS)
    if unknown:
        raise SceneError(origin, f"{field}.{unknown[0]}", f"unknown parameter (known: {', '.join(ALL_PARAMETERS)})")
    out = {}
    for k in ALL_PARAMETERS:
        value = values.get(k, OPTIONAL_PARAMETERS.get(k))
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SceneError(origin, f"{field}.{k}", f"must be a finite number, got {value!r}")
        out[k] = float(value)
    return out
