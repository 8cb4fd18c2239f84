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
import math
from pathlib import Path
from typing import Any, Iterable, Mapping

import jsonschema
import yaml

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
#: phi_avg leaves out this many largest diameters next to base and surface (at most h/4)
BAND_DIAMETERS = 2.0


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
        _check_dem_geometry(scene.data, scene.origin)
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
def _schema() -> dict:
    with open(SCHEMA_PATH) as fh:
        return yaml.safe_load(fh)


def default_parameter_set() -> str:
    """The parameter set a scene uses when it names none (the schema's ``model.parameter_set`` default)."""
    return _schema()["properties"]["model"]["properties"]["parameter_set"]["default"]


def _validator_with_defaults():
    base = jsonschema.Draft7Validator
    validate_properties = base.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, sub in properties.items():
                if "default" in sub and prop not in instance:
                    instance[prop] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(base, {"properties": set_defaults})


def _error_field(error: jsonschema.ValidationError) -> str:
    parts = []
    for p in error.absolute_path:
        parts.append(f"[{p}]" if isinstance(p, int) else (("." if parts else "") + str(p)))
    return "".join(parts) or "<top>"


def _best_error(error: jsonschema.ValidationError) -> jsonschema.ValidationError:
    # for oneOf failures, report the branch that got furthest
    return jsonschema.exceptions.best_match([error]) if not error.context else jsonschema.exceptions.best_match(error.context)


def validate_with_defaults(mapping: dict, origin: str) -> dict:
    """Validate ``mapping`` against the scene schema, filling defaults in place."""
    validator = _validator_with_defaults()(_schema())
    errors = sorted(validator.iter_errors(mapping), key=lambda e: len(list(e.absolute_path)))
    if errors:
        err = _best_error(errors[0])
        raise SceneError(origin, _error_field(err), err.message)
    # a second pass fills defaults inside branches the first pass created
    for err in validator.iter_errors(mapping):
        raise SceneError(origin, _error_field(err), err.message)
    return mapping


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
    """``["model.mu_s=0.4", "theta=27"]`` -> nested mapping (values parsed as YAML)."""
    result: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise SceneError("<command line>", item, "an override must read KEY=VALUE, e.g. model.mu_s=0.38")
        key, raw = item.split("=", 1)
        node = result
        parts = key.strip().split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = yaml.safe_load(raw)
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
    """Read a parameter set by name (``scene/parameters/NAME.yaml``) or by path."""
    cand = parameter_set_file(name_or_path, base_dir)
    if cand is not None:
        with open(cand) as fh:
            raw = yaml.safe_load(fh) or {}
        values = raw.get("values", {})
        missing = [p for p in PARAMETER_NAMES if p not in values]
        if missing:
            raise SceneError(str(cand), "values", f"parameter set lacks {', '.join(missing)}")
        return ParameterSet(
            name=str(raw.get("name", cand.stem)),
            calibrated=bool(raw.get("calibrated", False)),
            provenance=str(raw.get("provenance", "")).strip(),
            values=_parameter_values(values),
        )
    raise SceneError(origin, "model.parameter_set", f"no parameter set '{name_or_path}' (looked in {PARAMETER_DIR})")


def _parameter_values(values: Mapping[str, Any]) -> dict[str, float]:
    """Required parameters as given, optional ones defaulted (:data:`OPTIONAL_PARAMETERS`)."""
    out = {k: float(values[k]) for k in PARAMETER_NAMES}
    out.update({k: float(values.get(k, default)) for k, default in OPTIONAL_PARAMETERS.items()})
    return out


def resolve_mapping(mapping: Mapping[str, Any], origin: str = "<scene>", variant: str | None = None,
                    base_dir: Path | None = None) -> Scene:
    """Validate one case mapping and return the resolved :class:`Scene`."""
    data = copy.deepcopy(dict(mapping))
    if "cases" in data:
        raise SceneError(origin, "cases", "expand cases first (use read_scene_file)")
    # a resolved scene (results/<case>/scene.yaml) carries its variant and the parameter
    # values it ran with: reading it back gives the same scene
    variant = data.pop("variant", None) or variant
    recorded = data.pop("parameters", None)
    validate_with_defaults(data, origin)
    _check_physics(data, origin)
    if recorded is not None:
        pset = ParameterSet(name=str(recorded.get("set", "recorded")), calibrated=bool(recorded.get("calibrated")),
                            provenance=str(recorded.get("provenance", "")),
                            values=_parameter_values(recorded["values"]))
    else:
        pset = load_parameter_set(data["model"]["parameter_set"], origin, base_dir)
    overridden = tuple(p for p in ALL_PARAMETERS if p in data["model"])
    values = {**pset.values, **{p: float(data["model"][p]) for p in overridden}}
    _check_parameters(values, data, origin)
    pset = dataclasses.replace(pset, values=values, overridden=overridden)
    if isinstance(data["init"], dict):
        table = Path(data["init"]["table"])
        if not table.is_absolute() and base_dir is not None:
            table = base_dir / table
        if not table.is_file():
            raise SceneError(origin, "init.table", f"profile table '{table}' does not exist")
        data["init"]["table"] = str(table)
    scene = Scene(data=data, parameters=pset, origin=origin, variant=variant)
    if scene.has_dem:
        _check_dem_geometry(data, origin)
    if scene.has_dem and not data["dem"]["small"]["skip"]:
        small = dict(data, **{"depth": data["dem"]["small"]["depth"]})
        _check_dem_geometry(dict(small, dem=dict(data["dem"], base=data["dem"]["small"]["base"])), origin,
                            prefix="dem.small.")
    return scene


def read_scene_file(path: str | Path, overrides: Mapping[str, Any] | None = None) -> list[Scene]:
    """All cases of a scene file, resolved. ``overrides`` apply to every case."""
    path = Path(path)
    origin = str(path)
    try:
        with open(path) as fh:
            raw = yaml.safe_load(fh)
    except OSError as exc:
        raise SceneError(origin, "<file>", f"cannot read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise SceneError(origin, "<file>", f"not valid YAML: {exc}") from None
    if not isinstance(raw, dict):
        raise SceneError(origin, "<top>", "a scene file must be a mapping")
    cases = raw.pop("cases", None)
    if cases is not None and not isinstance(cases, dict):
        raise SceneError(origin, "cases", "must map a case key to its overrides")
    expanded = [raw] if not cases else [
        deep_merge(raw, {**case, "name": f"{raw.get('name', path.stem)}-{key}"}) for key, case in cases.items()
    ]
    return [resolve_mapping(deep_merge(m, overrides or {}), origin, base_dir=path.parent) for m in expanded]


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
    """Write the resolved scene (all defaults, parameter values and provenance) as YAML."""
    with open(path, "w") as fh:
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
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise SceneError(origin, "species", f"species names must be unique, repeated: {sorted(dup)}")
    total = sum(s["fraction"] for s in species)
    if abs(total - 1.0) > 1e-6:
        raise SceneError(origin, "species", f"fractions must sum to 1, they sum to {total:.6g}")
    dmin = min(s["d"] for s in species)
    if abs(dmin - 1.0) > 1e-9:
        raise SceneError(origin, "species", f"diameters are in units of the smallest, so the smallest must be 1, got {dmin}")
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
    if not data["t_end"] > 0:
        raise SceneError(origin, "t_end", f"must be positive, got {data['t_end']}")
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
    if num["cells"] < 8:
        raise SceneError(origin, "model.numerics.cells", f"at least 8 cells, got {num['cells']}")
    if num["surface_refinement"] < 1:
        raise SceneError(origin, "model.numerics.surface_refinement", "must be >= 1")
    if not (0 < num["rtol"] < 1 and num["atol"] > 0):
        raise SceneError(origin, "model.numerics", "rtol must lie in (0, 1) and atol be positive")
    for key in ("profile_times",):
        bad = [t for t in data["output"][key] if t < 0]
        if bad:
            raise SceneError(origin, f"output.{key}", f"times must be >= 0, got {bad}")
    if data["dem"] is not None:
        if not (0.0 < theta <= 45.0):
            raise SceneError(origin, "theta", f"a DEM scene needs 0 < theta <= 45 degrees, got {theta}")
        contact = data["dem"]["contact"]
        if not (0.0 < contact["restitution"] < 1.0):
            raise SceneError(origin, "dem.contact.restitution", f"must lie in (0, 1), got {contact['restitution']}")
        for key in ("kn", "friction", "collision_steps"):
            if not contact[key] > 0:
                raise SceneError(origin, f"dem.contact.{key}", f"must be positive, got {contact[key]}")


def _check_dem_geometry(data: Mapping[str, Any], origin: str, prefix: str = "dem.") -> None:
    dmax = max(s["d"] for s in data["species"])
    for axis, width in zip("xz", data["dem"]["base"]):
        if width < 4 * dmax:
            raise SceneError(origin, f"{prefix}base",
                             f"box {axis} width {width} is narrower than 4 largest diameters ({4 * dmax})")
    if data["depth"] < 2 * dmax:
        raise SceneError(origin, f"{prefix}depth" if prefix != "dem." else "depth",
                         f"depth {data['depth']} is less than two largest diameters ({2 * dmax})")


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
    if values["a"] * math.tan(math.radians(data["theta"])) >= 1:
        raise SceneError(origin, where("a"), "1 - a tan(theta) must be positive (pressure would vanish)")
