"""The scene schema (``scene.schema.yaml``): reading it, validating a mapping against it with
every default filled in, and naming the innermost field of a refusal."""

from __future__ import annotations

import copy
import functools
import math
from pathlib import Path
from typing import Any, Mapping

import jsonschema

from .errors import SceneError
from .yamlio import read_yaml

SCHEMA_PATH = Path(__file__).with_name("scene.schema.yaml")
#: fields of a scene file that relate its cases (overlays, extra comparisons): validated by
#: :func:`scene.files.read_scene_document` against their part of the schema, never part of one case
FILE_FIELDS = ("overlays", "compare")


@functools.lru_cache(maxsize=1)
def scene_schema() -> dict:
    """The scene schema, read once (read-only: defaults are copied out of it)."""
    return read_yaml(SCHEMA_PATH)


@functools.lru_cache(maxsize=1)
def _case_schema() -> dict:
    """The schema of one case: the scene schema without the file's own fields (:data:`FILE_FIELDS`)."""
    schema = copy.deepcopy(scene_schema())
    for key in FILE_FIELDS:
        schema["properties"].pop(key)
    return schema


@functools.lru_cache(maxsize=1)
def _file_fields_schema() -> dict:
    """The schema of a scene file's own fields (:data:`FILE_FIELDS`), defaults included."""
    return {"type": "object", "properties": {key: scene_schema()["properties"][key] for key in FILE_FIELDS}}


def default_parameter_set() -> str:
    """The parameter set a scene uses when it names none (the schema's ``model.parameter_set`` default)."""
    return scene_schema()["properties"]["model"]["properties"]["parameter_set"]["default"]


@functools.lru_cache(maxsize=1)
def _validator_with_defaults():
    """Draft 7 validation that fills each missing property's default in place (one class for
    all calls: building it per call was a fifth of the validation)."""
    base = jsonschema.Draft7Validator
    validate_properties = base.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, sub in properties.items():
                if "default" in sub and prop not in instance:
                    instance[prop] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(base, {"properties": set_defaults})


def _mapping_count(node: Any) -> int:
    """Number of mappings in a nested document (a filled default that is one is a new branch)."""
    if isinstance(node, dict):
        return 1 + sum(_mapping_count(v) for v in node.values())
    if isinstance(node, list):
        return sum(_mapping_count(v) for v in node)
    return 0


def _error_field(error: jsonschema.ValidationError, extra: str | None = None) -> str:
    parts = []
    for p in [*error.absolute_path, *([extra] if extra else [])]:
        parts.append(f"[{p}]" if isinstance(p, int) else (("." if parts else "") + str(p)))
    return "".join(parts) or "<top>"


def _is_kind_mismatch(error: jsonschema.ValidationError) -> bool:
    """The branch of a oneOf failed because the value is of another kind (not a branch's fault)."""
    return not error.relative_path and error.validator in ("type", "enum", "const")


def _innermost(error: jsonschema.ValidationError) -> jsonschema.ValidationError:
    """The error that names the innermost field: for a oneOf/anyOf, the branch of the value's
    kind (not "... is not of type 'null'" for a whole mapping), then its deepest error."""
    while error.context:
        branches: dict = {}
        for sub in error.context:
            branches.setdefault(sub.relative_schema_path[0], []).append(sub)
        fitting = [errs for errs in branches.values() if not any(_is_kind_mismatch(e) for e in errs)]
        if len(fitting) != 1:
            if not fitting:
                # every branch wants another kind: say which would do (a branch's values, else its type)
                allowed = []
                for errs in branches.values():
                    enum = next((e for e in errs if e.validator in ("enum", "const")), None)
                    values = (enum.validator_value if enum.validator == "enum" else [enum.validator_value]) if enum else []
                    allowed += [repr(v) for v in values] if enum else \
                        [str(e.validator_value) for e in errs if e.validator == "type"][:1]
                error.message = f"{error.instance!r} is none of: {', '.join(allowed)}"
            return error
        error = max(fitting[0], key=lambda e: len(e.absolute_path))
    return error


def _describe(error: jsonschema.ValidationError) -> tuple[str, str]:
    """(field, reason) of a schema error, naming the innermost field."""
    error = _innermost(error)
    if error.validator == "required":
        missing = next((r for r in error.validator_value if isinstance(error.instance, dict) and r not in error.instance),
                       None)
        if missing is not None:
            return _error_field(error, missing), "required field is missing"
    if error.validator == "additionalProperties" and isinstance(error.instance, dict):
        known = sorted(error.schema.get("properties", {}))
        extra = sorted(k for k in error.instance if k not in known)
        if extra:
            return _error_field(error, str(extra[0])), f"unknown field (allowed here: {', '.join(known)})"
    return _error_field(error), error.message


def validate_with_defaults(mapping: dict, origin: str, schema: Mapping[str, Any] | None = None) -> dict:
    """Validate ``mapping`` against the schema of one case (or ``schema``), filling defaults in place."""
    validator = _validator_with_defaults()(_case_schema() if schema is None else schema)
    branches = _mapping_count(mapping)
    for _ in range(2):
        errors = list(validator.iter_errors(mapping))
        if errors:
            described = [_describe(e) for e in errors]
            field, reason = max(described, key=lambda fr: fr[0].count(".") + fr[0].count("["))
            raise SceneError(origin, field, reason)
        # a second pass fills (and checks) the defaults inside branches the first pass created
        grown = _mapping_count(mapping)
        if grown == branches:
            break
        branches = grown
    _check_finite(mapping, origin)
    return mapping


def _check_finite(node: Any, origin: str, field: str = "") -> None:
    """Every number of a scene is finite (YAML's .nan and .inf pass the schema's type check)."""
    if isinstance(node, dict):
        for key, value in node.items():
            _check_finite(value, origin, f"{field}.{key}" if field else str(key))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            _check_finite(value, origin, f"{field}[{k}]")
    elif isinstance(node, float) and not math.isfinite(node):
        raise SceneError(origin, field, f"must be a finite number, got {node}")
