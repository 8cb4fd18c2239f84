"""Scene definition, validation and resolution.

A scene file (YAML) describes one case, or several through its ``cases`` mapping. Resolving
it means: expand the cases, validate against ``scene.schema.yaml`` while filling every
default, apply the physical checks that a schema cannot express, and merge the model
parameter set with the scene's overrides. Everything downstream (continuum solver, deck
generator, analysis, workflow) works on the resulting :class:`Scene`.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
from pathlib import Path
from typing import Any, Iterable, Mapping

import jsonschema
import yaml

from .yamlio import YamlError, parse_yaml, read_yaml

SCHEMA_PATH = Path(__file__).with_name("scene.schema.yaml")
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
VARIANTS = ("small", "paper")
#: a chute layer is at least this many largest diameters deep (a continuum needs several grains)
MIN_DEPTH_DIAMETERS = 2.0
#: finite volumes a model run may ask for
MAX_CELLS = 20000
#: rows of timeseries.csv and entries of output.profile_times a scene may ask for
MAX_TIMESERIES_ROWS = 200_000
MAX_PROFILE_TIMES = 1000
#: dump frames, restart files or thermo lines a DEM run may write (each a whole file or line per output)
MAX_DEM_OUTPUTS = 100_000
#: phi_avg leaves out this many largest diameters next to base and surface (at most h/4)
BAND_DIAMETERS = 2.0
#: fields of a scene file that relate its cases (overlays, extra comparisons): validated by
#: :func:`read_scene_document` against their part of the schema, never part of one case
FILE_FIELDS = ("overlays", "compare")


def bulk_band(diameters, h: float) -> float:
    """Band left out next to base and surface when averaging phi over the bulk: ``min(2 d_max, h/4)``.

    One definition for the model and the DEM (MODEL.md, observables), so that their phi_avg
    compare like for like.
    """
    return min(BAND_DIAMETERS * max(diameters), 0.25 * h)


class SceneError(ValueError):
    """A scene that cannot be used; the message names the file, the field and the reason."""

    def __init__(self, origin: str, field: str, reason: str):
        self.origin, self.field, self.reason = origin, field, reason
        super().__init__(f"{origin}: {field}: {reason}")


@dataclasses.dataclass(frozen=True)
class Species:
    """One particle species: ``d`` in units of the smallest diameter, overall volume fraction."""

    name: str
    d: float
    fraction: float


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


@dataclasses.dataclass(frozen=True)
class Scene:
    """A resolved, validated case. ``data`` holds the full mapping with all defaults."""

    data: Mapping[str, Any]
    parameters: ParameterSet
    origin: str = "<scene>"
    variant: str | None = None
    #: what resolving changed and the user should hear (e.g. a renormalised init table)
    notes: tuple[str, ...] = ()

    # -- convenient typed views -------------------------------------------------------
    @property
    def name(self) -> str:
        return self.data["name"]

    @property
    def species(self) -> tuple[Species, ...]:
        return tuple(Species(s["name"], float(s["d"]), float(s["fraction"])) for s in self.data["species"])

    @property
    def species_names(self) -> list[str]:
        return [s["name"] for s in self.data["species"]]

    @property
    def diameters(self) -> list[float]:
        return [float(s["d"]) for s in self.data["species"]]

    @property
    def fractions(self) -> list[float]:
        return [float(s["fraction"]) for s in self.data["species"]]

    @property
    def theta_deg(self) -> float:
        return float(self.data["theta"])

    @property
    def theta(self) -> float:
        """Inclination in radians."""
        return math.radians(self.data["theta"])

    @property
    def kind(self) -> str:
        return self.data["kind"]

    @property
    def shear(self):
        """The plane-shear cell of a ``kind: shear`` scene (:class:`scene.shear.ShearCell`)."""
        from .shear import ShearCell

        if self.kind != "shear":
            raise SceneError(self.origin, "kind", f"a {self.kind} scene has no shear cell")
        return ShearCell.from_data(self.data)

    @property
    def depth(self) -> float:
        return float(self.data["depth"])

    @property
    def t_end(self) -> float:
        return float(self.data["t_end"])

    @property
    def init(self) -> str | Mapping[str, Any]:
        return self.data["init"]

    @property
    def model(self) -> Mapping[str, Any]:
        return self.data["model"]

    @property
    def output(self) -> Mapping[str, Any]:
        return self.data["output"]

    @property
    def dem(self) -> Mapping[str, Any] | None:
        return self.data["dem"]

    @property
    def has_dem(self) -> bool:
        return self.data["dem"] is not None

    @property
    def params(self) -> Mapping[str, float]:
        """Model parameter values (parameter set merged with the scene's overrides)."""
        return self.parameters.values

    @property
    def start_shear(self) -> float:
        """Surface downhill velocity (sqrt(g d_s)) of the layer at t = 0, a linear profile from
        zero at the base: the DEM variant's start-up shear (``dem.start_shear``), else 0 (rest)."""
        return float(self.data["dem"]["start_shear"]) if self.has_dem else 0.0

    def profile_times(self) -> list[float]:
        """Times at which profiles are written (always 0 and t_end, and a DEM restart time)."""
        times = list(self.output["profile_times"]) or [self.t_end * k / 5 for k in range(6)]
        restart = self.data["dem"]["restart_model_at"] if self.has_dem else None
        times = sorted({0.0, *map(float, times), self.t_end, *([float(restart)] if restart is not None else [])})
        return [t for t in times if t <= self.t_end]

    def timeseries_dt(self) -> float:
        return float(self.output["timeseries_dt"]) or self.t_end / 500.0

    def at_variant(self, variant: str) -> "Scene":
        """This DEM scene at a DEM variant: ``small`` (default scale) or ``paper``.

        The small variant keeps sizes, fractions, angle and arrangement, and takes base,
        depth, duration and seeds from ``dem.small``. Model-only scenes have no variant.
        """
        if variant not in VARIANTS:
            raise SceneError(self.origin, "variant", f"unknown variant '{variant}', use one of {VARIANTS}")
        if not self.has_dem:
            raise SceneError(self.origin, "dem", "a model-only scene has no DEM variant")
        if self.kind == "shear":
            raise SceneError(self.origin, "kind", "a shear cell has one size (shear.box, shear.gap): no DEM variant")
        data = copy.deepcopy(dict(self.data))
        if variant == "small":
            small = data["dem"]["small"]
            if small["skip"]:
                raise SceneError(self.origin, "dem.small.skip", f"no small-scale DEM variant: {small['skip']}")
            data["depth"], data["t_end"] = small["depth"], small["t_end"]
            data["dem"]["base"], data["dem"]["seeds"] = small["base"], small["seeds"]
            data["dem"]["restart_model_at"] = small["restart_model_at"]
            data["dem"]["mpi_ranks"] = small["mpi_ranks"]
            data["dem"]["start_shear"] = small["start_shear"]
            # profile times given for the paper size make no sense beyond the small t_end
            data["output"]["profile_times"] = [t for t in data["output"]["profile_times"] if t <= small["t_end"]]
            if data["output"]["timeseries_dt"] > small["t_end"] / 10:
                data["output"]["timeseries_dt"] = 0
        scene = dataclasses.replace(self, data=data, variant=variant)
        check_dem_run(scene)
        return scene

    def with_changes(self, **fields: Any) -> "Scene":
        """A copy with top-level fields replaced, re-validated (e.g. ``depth=``, ``init=``)."""
        data = copy.deepcopy(dict(self.data))
        data.update(fields)
        return resolve_mapping(data, origin=self.origin, variant=self.variant)

    def with_parameter_set(self, name_or_path: str | Path) -> "Scene":
        """This scene with another parameter set (a name or a path); its own overrides still win."""
        data = copy.deepcopy(dict(self.data))
        data["model"]["parameter_set"] = str(name_or_path)
        return resolve_mapping(data, origin=self.origin, variant=self.variant)

    def with_refitted_set(self, path: str | Path) -> "Scene":
        """This scene with a refitted parameter set, unless it names a set of its own (its own
        values still override either way)."""
        if self.model["parameter_set"] != default_parameter_set():
            return self
        return self.with_parameter_set(path)

    def to_dict(self) -> dict[str, Any]:
        """The resolved scene, every default filled in, with the parameter values used."""
        out = copy.deepcopy(dict(self.data))
        out["variant"] = self.variant
        out["parameters"] = {
            "set": self.parameters.name,
            "calibrated": self.parameters.calibrated,
            "provenance": self.parameters.provenance,
            "overridden": list(self.parameters.overridden),
            "values": dict(self.parameters.values),
        }
        return out


# ----------------------------------------------------------------------------------------
# loading
# ----------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _schema() -> dict:
    """The scene schema, read once (read-only: defaults are copied out of it)."""
    return read_yaml(SCHEMA_PATH)


@functools.lru_cache(maxsize=1)
def _case_schema() -> dict:
    """The schema of one case: the scene schema without the file's own fields (:data:`FILE_FIELDS`)."""
    schema = copy.deepcopy(_schema())
    for key in FILE_FIELDS:
        schema["properties"].pop(key)
    return schema


@functools.lru_cache(maxsize=1)
def _file_fields_schema() -> dict:
    """The schema of a scene file's own fields (:data:`FILE_FIELDS`), defaults included."""
    return {"type": "object", "properties": {key: _schema()["properties"][key] for key in FILE_FIELDS}}


def default_parameter_set() -> str:
    """The parameter set a scene uses when it names none (the schema's ``model.parameter_set`` default)."""
    return _schema()["properties"]["model"]["properties"]["parameter_set"]["default"]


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
                    enum = next((e for e in errs if e.validator == "enum"), None)
                    allowed += [repr(v) for v in enum.validator_value] if enum else \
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


def deep_merge(base: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Recursive dict merge; ``overrides`` wins, lists are replaced whole."""
    out = copy.deepcopy(dict(base))
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def parse_overrides(items: Iterable[str]) -> dict[str, Any]:
    """``["model.mu_s=0.4", "theta=27"]`` -> nested mapping (values parsed as YAML, ``2e4`` a number)."""
    result: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise SceneError("<command line>", f"--set {item}", "an override must read KEY=VALUE, e.g. model.mu_s=0.38")
        key, raw = item.split("=", 1)
        parts = key.strip().split(".")
        if not all(p.strip() for p in parts):
            raise SceneError("<command line>", f"--set {item}", "the key must be a dotted field name, e.g. model.mu_s")
        try:
            value = parse_yaml(raw)
        except YamlError as exc:
            raise SceneError("<command line>", f"--set {key.strip()}", exc.reason) from None
        node = result
        for depth, part in enumerate(parts[:-1]):
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise SceneError("<command line>", f"--set {key.strip()}",
                                 f"{'.'.join(parts[:depth + 1])} is set to a value by another --set")
        if isinstance(node.get(parts[-1]), dict) and not isinstance(value, dict):
            raise SceneError("<command line>", f"--set {key.strip()}", "its fields are set by another --set")
        node[parts[-1]] = value
    return result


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
        from .parameter_sets import read_parameter_set_file  # the file format's one owner

        raw = read_parameter_set_file(cand, copy_document=False)   # read here, not changed
        return ParameterSet(
            name=str(raw.get("name", cand.stem)),
            calibrated=bool(raw.get("calibrated", False)),
            provenance=str(raw.get("provenance", "")).strip(),
            values=_parameter_values(raw["values"], str(cand), "values"),
        )
    raise SceneError(origin, "model.parameter_set", f"no parameter set '{name_or_path}' (looked in {PARAMETER_DIR})")


def _parameter_values(values: Mapping[str, Any], origin: str = "<parameters>", field: str = "values") -> dict[str, float]:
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


def resolve_mapping(mapping: Mapping[str, Any], origin: str = "<scene>", variant: str | None = None,
                    base_dir: Path | None = None) -> Scene:
    """Validate one case mapping and return the resolved :class:`Scene`.

    The one validation path of every entry point: the schema (defaults filled), the physical
    checks a schema cannot express (:func:`_check_physics`), the parameter set and its values,
    an initial table's columns, bounds, time and inventory, and the DEM geometry of both
    variants. Raises :class:`SceneError` naming the innermost field.
    """
    if not isinstance(mapping, Mapping):
        raise SceneError(origin, "<top>", f"a scene must be a mapping, got a {type(mapping).__name__}")
    data = copy.deepcopy(dict(mapping))
    if "cases" in data:
        raise SceneError(origin, "cases", "expand cases first (use read_scene_file)")
    for key in FILE_FIELDS:
        if key in data:
            raise SceneError(origin, key, "a field of the scene file (it relates the file's cases), not of one case")
    # a resolved scene (results/<case>/scene.yaml) carries its variant and the parameter
    # values it ran with: reading it back gives the same scene
    variant = data.pop("variant", None) or variant
    if variant is not None and variant not in VARIANTS:
        raise SceneError(origin, "variant", f"unknown variant {variant!r}, use one of {VARIANTS}")
    recorded = data.pop("parameters", None)
    validate_with_defaults(data, origin)
    _check_physics(data, origin)
    if recorded is not None:
        if not isinstance(recorded, dict) or not isinstance(recorded.get("values"), dict):
            raise SceneError(origin, "parameters.values", "a resolved scene's parameters need a 'values' mapping")
        pset = ParameterSet(name=str(recorded.get("set", "recorded")), calibrated=bool(recorded.get("calibrated")),
                            provenance=str(recorded.get("provenance", "")),
                            values=_parameter_values(recorded["values"], origin, "parameters.values"))
    else:
        pset = load_parameter_set(data["model"]["parameter_set"], origin, base_dir)
    overridden = tuple(p for p in ALL_PARAMETERS if p in data["model"])
    values = {**pset.values, **{p: float(data["model"][p]) for p in overridden}}
    _check_parameters(values, data, origin)
    pset = dataclasses.replace(pset, values=values, overridden=overridden)
    notes = []
    if isinstance(data["init"], dict):
        table = Path(data["init"]["table"])
        if not table.is_absolute() and base_dir is not None:
            table = base_dir / table
        if not table.is_file():
            raise SceneError(origin, "init.table", f"profile table '{table}' does not exist")
        data["init"]["table"] = str(table)
        from .init_table import check_init_table

        _, note = check_init_table(data, origin)
        if note:
            notes.append(note)
    scene = Scene(data=data, parameters=pset, origin=origin, variant=variant, notes=tuple(notes))
    if scene.kind == "shear":
        return scene
    if scene.has_dem:
        _check_dem_geometry(data, origin)
    if scene.has_dem and not data["dem"]["small"]["skip"]:
        small = dict(data, **{"depth": data["dem"]["small"]["depth"], "t_end": data["dem"]["small"]["t_end"]})
        _check_dem_geometry(dict(small, dem=dict(data["dem"], base=data["dem"]["small"]["base"])), origin,
                            prefix="dem.small.")
    return scene


@dataclasses.dataclass(frozen=True)
class Overlay:
    """Two cases of a scene file drawn together (``overlays`` in the scene schema).

    ``name`` is ``<file name>-<overlay name>`` (as a case's), ``cases`` the two case names
    (first: lines, second: symbols), ``legend`` their labels.
    """

    name: str
    cases: tuple[str, str]
    legend: tuple[str, str]


@dataclasses.dataclass(frozen=True)
class SceneFile:
    """A scene file resolved: its cases, and what it asks to be drawn and compared beyond them.

    ``overlays``: the :class:`Overlay` pairs (in the file's order); ``compare``: the file's
    ``compare`` mapping, defaults filled (``phi_composition``: bool).
    """

    path: Path
    scenes: tuple[Scene, ...]
    overlays: tuple[Overlay, ...] = ()
    compare: Mapping[str, Any] = dataclasses.field(default_factory=dict)


def read_scene_file(path: str | Path, overrides: Mapping[str, Any] | None = None) -> list[Scene]:
    """All cases of a scene file, resolved (:func:`read_scene_document` without its file fields)."""
    return list(read_scene_document(path, overrides).scenes)


def read_scene_document(path: str | Path, overrides: Mapping[str, Any] | None = None) -> SceneFile:
    """A scene file: all its cases, resolved, and its own fields (overlays, comparisons), checked.

    ``overrides`` apply to every case. A refusal inside a case names the case's field
    (``cases.<key>.<field>``) when the case sets it, else the file's own field; a refusal of
    an overlay names it by position (``overlays[0].cases[1]``).
    """
    path = Path(path)
    origin = str(path)
    if path.is_dir():
        raise SceneError(origin, "<file>", "is a folder, not a scene file")
    try:
        raw = read_yaml(path)
    except YamlError as exc:
        raise SceneError(origin, "<file>", exc.reason) from None
    if not isinstance(raw, dict):
        raise SceneError(origin, "<top>", f"a scene file must be a mapping, got {type(raw).__name__}"
                                          + (" (the file is empty)" if raw is None else ""))
    own = validate_with_defaults({key: raw.pop(key) for key in FILE_FIELDS if key in raw}, origin,
                                 _file_fields_schema())
    cases = raw.pop("cases", None)
    if cases is not None and not isinstance(cases, dict):
        raise SceneError(origin, "cases", "must map a case key to its overrides")
    for key, case in (cases or {}).items():
        if not isinstance(case, dict):
            raise SceneError(origin, f"cases.{key}", f"must be a mapping of overrides, got {case!r}")
        if "name" in case or "cases" in case:
            raise SceneError(origin, f"cases.{key}.{'name' if 'name' in case else 'cases'}",
                             "a case takes its name from the file's name and its key, and holds no cases")
        for field in FILE_FIELDS:
            if field in case:
                raise SceneError(origin, f"cases.{key}.{field}",
                                 "a field of the scene file (it relates the file's cases), not of one case")
    if not cases:
        scenes = [resolve_mapping(deep_merge(raw, overrides or {}), origin, base_dir=path.parent)]
    else:
        scenes = []
        for key, case in cases.items():
            merged = deep_merge(deep_merge(raw, {**case, "name": f"{raw.get('name', path.stem)}-{key}"}),
                                overrides or {})
            try:
                scenes.append(resolve_mapping(merged, origin, base_dir=path.parent))
            except SceneError as exc:
                top = exc.field.split(".")[0].split("[")[0]
                if top in case and not (overrides and top in overrides):
                    raise SceneError(origin, f"cases.{key}.{exc.field}", exc.reason) from None
                raise SceneError(origin, exc.field, f"{exc.reason} (in case {key})") from None
    prefix = raw.get("name", path.stem)
    by_key = {key: sc for key, sc in zip(cases or {}, scenes)}
    overlays = _check_overlays(own["overlays"], by_key, prefix, origin)
    _check_compare(own["compare"], scenes, origin)
    return SceneFile(path=path, scenes=tuple(scenes), overlays=overlays, compare=own["compare"])


def _check_overlays(items: list, by_key: Mapping[str, Scene], prefix: str, origin: str) -> tuple[Overlay, ...]:
    """The file's overlays as :class:`Overlay` pairs; refuses an overlay the file cannot draw."""
    if items and not by_key:
        raise SceneError(origin, "overlays", "a file without cases has no two cases to overlay")
    overlays, names = [], set()
    for k, item in enumerate(items):
        where = f"overlays[{k}]"
        if item["name"] in names:
            raise SceneError(origin, f"{where}.name", f"'{item['name']}' names another overlay of this file too")
        names.add(item["name"])
        for j, key in enumerate(item["cases"]):
            if key not in by_key:
                raise SceneError(origin, f"{where}.cases[{j}]",
                                 f"no case '{key}' in this file (its cases: {', '.join(by_key)})")
            if by_key[key].kind != "chute":
                raise SceneError(origin, f"{where}.cases[{j}]",
                                 f"case '{key}' is an {by_key[key].kind} case: an overlay draws two chute runs")
        first, second = (by_key[key] for key in item["cases"])
        if first is second:
            raise SceneError(origin, f"{where}.cases[1]", "the same case as cases[0]: an overlay draws two cases")
        overlays.append(Overlay(name=f"{prefix}-{item['name']}", cases=(first.name, second.name),
                                legend=tuple(item.get("legend", item["cases"]))))
    return tuple(overlays)


def _check_compare(compare: Mapping[str, Any], scenes: list[Scene], origin: str) -> None:
    """Refuses a comparison the file's cases cannot have (the composition model of a DEM case)."""
    if not compare["phi_composition"]:
        return
    dem = [sc for sc in scenes if sc.has_dem]
    if not dem:
        raise SceneError(origin, "compare.phi_composition", "the file has no DEM case to compare with the model")
    for sc in dem:
        try:
            sc.with_changes(model={**sc.model, "phi_composition": True})
        except SceneError as exc:
            raise SceneError(origin, "compare.phi_composition",
                             f"case {sc.name} cannot run with model.phi_composition: {exc.reason}") from None


def load_scene(source: str | Path | Mapping[str, Any], case: str | None = None,
               overrides: Mapping[str, Any] | None = None) -> Scene:
    """One resolved case from a file (``case``: its name, needed when the file has several) or a mapping."""
    if isinstance(source, Mapping):
        return resolve_mapping(deep_merge(source, overrides or {}))
    scenes = read_scene_file(source, overrides)
    if case is None:
        if len(scenes) > 1:
            names = ", ".join(s.name for s in scenes)
            raise SceneError(str(source), "cases", f"file holds several cases ({names}); name one")
        return scenes[0]
    for s in scenes:
        if s.name == case or s.name.endswith(f"-{case}"):
            return s
    raise SceneError(str(source), "cases", f"no case '{case}'")


def load_case(path: str | Path, case: str, variant: str | None = None,
              changes: Mapping[str, Any] | None = None) -> Scene:
    """A workflow case: ``case`` of the scene file at ``path``, at a DEM ``variant`` if given,
    with ``changes`` (top-level fields, merged into the scene's own) on top, re-validated.

    ``changes`` derive a case from a scene (accuracy: a second seed, a larger box, a shorter run).
    """
    sc = load_scene(path, case=case)
    if variant:
        sc = sc.at_variant(variant)
    if changes:
        merged = deep_merge(sc.data, changes)
        sc = sc.with_changes(**{key: merged[key] for key in changes})
    return sc


def write_scene(scene: Scene, path: str | Path) -> None:
    """Write the resolved scene (all defaults, parameter values and provenance) as YAML, all or nothing."""
    from .outputs import atomic_output_file

    with atomic_output_file(path) as tmp, open(tmp, "w") as fh:
        yaml.safe_dump(scene.to_dict(), fh, sort_keys=False)


# ----------------------------------------------------------------------------------------
# checks a schema cannot express
# ----------------------------------------------------------------------------------------
def _check_physics(data: dict, origin: str) -> None:
    species = data["species"]
    names = [s["name"] for s in species]
    for i, s in enumerate(species):
        if not (s["d"] > 0 and math.isfinite(s["d"])):
            raise SceneError(origin, f"species[{i}].d", f"diameter must be positive, got {s['d']}")
        if not (0.0 <= s["fraction"] <= 1.0):
            raise SceneError(origin, f"species[{i}].fraction", f"must lie in [0, 1], got {s['fraction']}")
        if s["fraction"] == 0.0:
            raise SceneError(origin, f"species[{i}].fraction",
                             f"is 0: species '{s['name']}' would hold no material (y_com undefined); leave it out")
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise SceneError(origin, "species", f"species names must be unique, repeated: {sorted(dup)}")
    total = sum(s["fraction"] for s in species)
    if abs(total - 1.0) > 1e-6:
        raise SceneError(origin, "species", f"fractions must sum to 1, they sum to {total:.6g}")
    dmin = min(s["d"] for s in species)
    if abs(dmin - 1.0) > 1e-9:
        raise SceneError(origin, "species", f"diameters are in units of the smallest, so the smallest must be 1, got {dmin}")
    if data["kind"] == "shear":
        _check_shear_cell(data, origin)
        return
    if data["shear"] is not None:
        raise SceneError(origin, "shear", f"only a `kind: shear` scene has a shear cell (this is a {data['kind']})")
    theta = data["theta"]
    if not (0.0 < theta < 90.0):
        raise SceneError(origin, "theta", f"inclination must lie in (0, 90) degrees, got {theta}")
    if data["kind"] == "alpha_map":
        if data["dem"] is not None:
            raise SceneError(origin, "dem", "an alpha_map scene is model-only")
        data.setdefault("depth", 1.0)
        data.setdefault("t_end", 1.0)
    if not data["depth"] > 0:
        raise SceneError(origin, "depth", f"must be positive, got {data['depth']}")
    dmax = max(s["d"] for s in species)
    if data["kind"] == "chute" and data["depth"] < MIN_DEPTH_DIAMETERS * dmax:
        raise SceneError(origin, "depth", f"{data['depth']:g} is thinner than {MIN_DEPTH_DIAMETERS:g} largest "
                                          f"diameters ({MIN_DEPTH_DIAMETERS * dmax:g} d_s): no continuum layer")
    if not data["t_end"] > 0:
        raise SceneError(origin, "t_end", f"must be positive, got {data['t_end']}")
    _check_output(data, origin)
    model = data["model"]
    lift = model["lift"]
    if lift["enabled"]:
        for key in ("A", "B"):
            if lift[key] is None:
                raise SceneError(origin, f"model.lift.{key}",
                                 "lift is enabled but has no value (the paper gives none; supply A and B)")
    if model["phi_composition"] and not (model["dilatancy"] and model["velocity"] == "solve"):
        raise SceneError(origin, "model.phi_composition",
                         "the composition-dependent phi_max needs dilatancy: true and velocity: solve")
    if model["evolve"] is not None:
        evolve = model["evolve"]
        unknown = [n for n in evolve if n not in names]
        if unknown:
            raise SceneError(origin, "model.evolve", f"unknown species {unknown}; species are {names}")
        if len(set(evolve)) != len(names) - 1 or len(evolve) != len(names) - 1:
            raise SceneError(origin, "model.evolve",
                             f"name N-1 = {len(names) - 1} distinct species (the last one is 1 - sum)")
    num = model["numerics"]
    _whole_numbers(data)
    if num["cells"] < 8:
        raise SceneError(origin, "model.numerics.cells", f"at least 8 cells, got {num['cells']}")
    if num["cells"] > MAX_CELLS:
        raise SceneError(origin, "model.numerics.cells", f"at most {MAX_CELLS} cells, got {num['cells']}")
    if num["surface_refinement"] < 1:
        raise SceneError(origin, "model.numerics.surface_refinement", f"must be >= 1, got {num['surface_refinement']}")
    if not 0 < num["rtol"] < 1:
        raise SceneError(origin, "model.numerics.rtol", f"must lie in (0, 1), got {num['rtol']}")
    if not num["atol"] > 0:
        raise SceneError(origin, "model.numerics.atol", f"must be positive, got {num['atol']}")
    if not 2 <= num["newton_iterations"] <= 20:
        raise SceneError(origin, "model.numerics.newton_iterations",
                         f"must lie in 2..20 (scipy's BDF takes 4), got {num['newton_iterations']}")
    if num["max_step"] < 0:
        raise SceneError(origin, "model.numerics.max_step", f"must be >= 0 (0: no limit), got {num['max_step']}")
    if not model["shear_rate_regularisation"] > 0:
        raise SceneError(origin, "model.shear_rate_regularisation",
                         f"must be positive, got {model['shear_rate_regularisation']}")
    if data["dem"] is not None:
        if not (0.0 < theta <= 45.0):
            raise SceneError(origin, "theta", f"a DEM scene needs 0 < theta <= 45 degrees, got {theta}")
        _check_contact(data["dem"]["contact"], origin)
        _check_dem_settings(data, origin)


def _check_contact(contact: dict, origin: str) -> None:
    """``dem.contact``, the same for chutes and shear cells: restitution in (0, 1), the rest positive."""
    if not (0.0 < contact["restitution"] < 1.0):
        raise SceneError(origin, "dem.contact.restitution", f"must lie in (0, 1), got {contact['restitution']}")
    for key in ("kn", "kt_over_kn", "friction", "collision_steps"):
        if not contact[key] > 0:
            raise SceneError(origin, f"dem.contact.{key}", f"must be positive, got {contact[key]}")


def _check_shear_cell(data: dict, origin: str) -> None:
    """A ``kind: shear`` scene: the cell (:func:`scene.shear.check_shear`), then the DEM fields
    it shares with the chutes (contact law, seeds, sampling)."""
    from .shear import check_shear

    check_shear(data, origin)
    _check_output(data, origin)
    _check_contact(data["dem"]["contact"], origin)
    _whole_numbers(data)
    _check_dem_settings(data, origin)


def _whole_numbers(data: dict) -> None:
    """Integer fields given as integral floats (``cells: 1e3`` reads as 1000.0, which the schema
    accepts as an integer) become ints, as the solver and the deck need."""
    num = data["model"]["numerics"]
    num["cells"] = int(num["cells"])
    num["newton_iterations"] = int(num["newton_iterations"])
    num["face_order"] = int(num["face_order"])
    if data["dem"] is not None:
        dem = data["dem"]
        dem["mpi_ranks"] = int(dem["mpi_ranks"])
        dem["seeds"] = [int(x) for x in dem["seeds"]]
        dem["small"]["mpi_ranks"] = int(dem["small"]["mpi_ranks"])
        dem["small"]["seeds"] = [int(x) for x in dem["small"]["seeds"]]


def _check_output(data: dict, origin: str) -> None:
    """Output times inside the run, and no more rows than a table can sensibly hold."""
    out, t_end = data["output"], data["t_end"]
    bad = [t for t in out["profile_times"] if t < 0]
    if bad:
        raise SceneError(origin, "output.profile_times", f"times must be >= 0, got {bad}")
    if len(out["profile_times"]) > MAX_PROFILE_TIMES:
        raise SceneError(origin, "output.profile_times",
                         f"{len(out['profile_times'])} times, at most {MAX_PROFILE_TIMES}")
    dt = out["timeseries_dt"]
    if dt < 0:
        raise SceneError(origin, "output.timeseries_dt", f"must be >= 0 (0: t_end/500), got {dt}")
    if dt > 0 and t_end / dt > MAX_TIMESERIES_ROWS:
        raise SceneError(origin, "output.timeseries_dt",
                         f"{dt:g} gives {t_end / dt:.3g} rows to t_end = {t_end:g}, more than {MAX_TIMESERIES_ROWS}; "
                         f"use at least {t_end / MAX_TIMESERIES_ROWS:.3g}")


def _check_dem_settings(data: dict, origin: str) -> None:
    """DEM fields of both variants that the deck would otherwise refuse late, blaming another field."""
    dem = data["dem"]
    small = dem["small"]
    if not small["skip"]:
        if not small["t_end"] > 0:
            raise SceneError(origin, "dem.small.t_end", f"must be positive, got {small['t_end']}")
        if not small["depth"] > 0:
            raise SceneError(origin, "dem.small.depth", f"must be positive, got {small['depth']}")
        if small["mpi_ranks"] < 1:
            raise SceneError(origin, "dem.small.mpi_ranks", f"must be >= 1, got {small['mpi_ranks']}")
    if dem["mpi_ranks"] < 0:
        raise SceneError(origin, "dem.mpi_ranks", f"must be >= 0 (0: by size), got {dem['mpi_ranks']}")
    for field, seeds in (("dem.seeds", dem["seeds"]), ("dem.small.seeds", small["seeds"])):
        bad = [x for x in seeds if x < 1]
        if bad:
            raise SceneError(origin, field, f"LAMMPS seeds must be positive integers, got {bad}")
        if len(set(seeds)) != len(seeds):
            raise SceneError(origin, field, f"seeds must differ (repeated: {sorted({x for x in seeds if seeds.count(x) > 1})})")
    for field, at, t_end in (("dem.restart_model_at", dem["restart_model_at"], data["t_end"]),
                             ("dem.small.restart_model_at", small["restart_model_at"], small["t_end"])):
        if at is not None and not 0 < at < t_end:
            raise SceneError(origin, field, f"must lie in (0, t_end = {t_end:g}), got {at:g}")
    rough = dem["base_roughness"]
    for key in ("d", "layers"):
        if not rough[key] > 0:
            raise SceneError(origin, f"dem.base_roughness.{key}", f"must be positive, got {rough[key]}")
    sampling = dem["sampling"]
    for key in ("dump_interval", "restart_interval", "thermo_interval", "bin_width", "average_window"):
        if not sampling[key] > 0:
            raise SceneError(origin, f"dem.sampling.{key}", f"must be positive, got {sampling[key]}")
    settle = dem["settle"]
    for key in ("max_time", "ke_per_particle"):
        if not settle[key] > 0:
            raise SceneError(origin, f"dem.settle.{key}", f"must be positive, got {settle[key]}")


def check_dem_run(scene: Scene) -> None:
    """The DEM run of a scene at its variant (box, depth, and sampling against its duration);
    :meth:`Scene.at_variant` and the deck (``lammps_inputs.layout.check_scene``) call it."""
    _check_dem_geometry(scene.data, scene.origin, prefix="dem.small." if scene.variant == "small" else "dem.",
                        timing=True)


def _check_dem_geometry(data: Mapping[str, Any], origin: str, prefix: str = "dem.", timing: bool = False) -> None:
    """Box, depth and (``timing``: when the variant is the one to run) sampling against the
    duration of one DEM variant (``prefix`` names the variant's fields)."""
    dmax = max(s["d"] for s in data["species"])
    dem = data["dem"]
    for axis, width in zip("xz", dem["base"]):
        if width < 4 * dmax:
            raise SceneError(origin, f"{prefix}base",
                             f"box {axis} width {width} is narrower than 4 largest diameters ({4 * dmax})")
    d_base = dem["base_roughness"]["d"]
    if d_base > min(dem["base"]) / 4:
        raise SceneError(origin, "dem.base_roughness.d",
                         f"base sphere diameter {d_base:g} is wider than a quarter of the {prefix}base "
                         f"{min(dem['base']):g} d_s (the base needs several spheres across)")
    if data["depth"] < 2 * dmax:
        raise SceneError(origin, f"{prefix}depth" if prefix != "dem." else "depth",
                         f"depth {data['depth']} is less than two largest diameters ({2 * dmax})")
    t_end = data["t_end"]
    t_field = "dem.small.t_end" if prefix == "dem.small." else "t_end"
    for key in () if not timing else ("dump_interval", "restart_interval", "thermo_interval"):
        if dem["sampling"][key] > t_end:
            raise SceneError(origin, f"dem.sampling.{key}",
                             f"{dem['sampling'][key]:g} exceeds {t_field} = {t_end:g} (no frame after the tilt)")
        if t_end / dem["sampling"][key] > MAX_DEM_OUTPUTS:
            raise SceneError(origin, f"dem.sampling.{key}",
                             f"{dem['sampling'][key]:g} gives {t_end / dem['sampling'][key]:.3g} outputs to {t_field} = "
                             f"{t_end:g}, more than {MAX_DEM_OUTPUTS}; use at least {t_end / MAX_DEM_OUTPUTS:.3g}")
    if dem["sampling"]["bin_width"] > data["depth"] / 4:
        raise SceneError(origin, "dem.sampling.bin_width",
                         f"{dem['sampling']['bin_width']:g} is wider than a quarter of the {prefix if prefix != 'dem.' else ''}"
                         f"depth {data['depth']:g}: too few bins for a profile")


def _check_parameters(values: Mapping[str, float], data: Mapping[str, Any], origin: str) -> None:
    def where(p):
        return f"model.{p}" if p in data["model"] else f"model.parameter_set[{p}]"

    for p in ("I0", "phi_max", "c", "b", "R1", "R2"):
        if not values[p] > 0:
            raise SceneError(origin, where(p), f"must be positive, got {values[p]}")
    for p in ("mu_s", "beta", "lambda1", "lambda2"):
        if values[p] < 0:
            raise SceneError(origin, where(p), f"must be >= 0, got {values[p]}")
    if not values["mu_m"] > values["mu_s"]:
        raise SceneError(origin, where("mu_m"), f"mu_m ({values['mu_m']}) must exceed mu_s ({values['mu_s']})")
    if not values["phi_max"] < 1:
        raise SceneError(origin, where("phi_max"), f"must be below 1, got {values['phi_max']}")
    phi_min = data["model"]["phi_min"]
    if not (0 < phi_min < values["phi_max"]):
        raise SceneError(origin, "model.phi_min", f"must lie in (0, phi_max = {values['phi_max']}), got {phi_min}")
    phi_fixed = data["model"]["phi_fixed"]
    if phi_fixed is not None and not (0 < phi_fixed < 1):
        raise SceneError(origin, "model.phi_fixed", f"must lie in (0, 1), got {phi_fixed}")
    if data["kind"] != "shear" and values["a"] * math.tan(math.radians(data["theta"])) >= 1:
        raise SceneError(origin, where("a"), "1 - a tan(theta) must be positive (pressure would vanish)")
