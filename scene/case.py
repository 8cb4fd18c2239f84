"""One case: the :class:`Scene` type and :func:`resolve_mapping`, the one validation path of
every entry point.

Resolving a case mapping means: validate it against ``scene.schema.yaml`` while filling every
default (:mod:`scene.schema`), apply the checks that a schema cannot express
(:mod:`scene.checks`), and merge the model parameter set (:mod:`scene.parameter_sets`) with
the scene's overrides. Scene files and their cases are read by :mod:`scene.files`. Everything
downstream (continuum solver, deck generator, analysis, workflow) works on the resulting
:class:`Scene`.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

from .checks import check_dem_geometry, check_dem_run, check_parameters, check_physics
from .errors import SceneError
from .given_flow import check_given_flow
from .init_table import check_init_table
from .parameter_sets import ALL_PARAMETERS, ParameterSet, load_parameter_set, parameter_values
from .schema import FILE_FIELDS, default_parameter_set, validate_with_defaults
from .shear import ShearCell

VARIANTS = ("small", "paper")


@dataclasses.dataclass(frozen=True)
class Species:
    """One particle species: ``d`` in units of the smallest diameter, overall volume fraction."""

    name: str
    d: float
    fraction: float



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
        restart = [float(restart)] if isinstance(restart, (int, float)) else []   # well_mixed: the DEM's
        times = sorted({0.0, *map(float, times), self.t_end, *restart})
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
        """A copy with top-level fields replaced, re-validated (e.g. ``depth=``, ``init=``).

        A shorter ``t_end`` without new ``output`` keeps the profile times it reaches, as a
        variant does (a derived case: a shorter run of the scene)."""
        data = copy.deepcopy(dict(self.data))
        data.update(fields)
        if "t_end" in fields and "output" not in fields:
            data["output"]["profile_times"] = [t for t in data["output"]["profile_times"] if t <= fields["t_end"]]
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

    def setup_digest(self) -> str:
        """Fingerprint of this DEM run's set-up (:func:`setup_digest_of` of its data)."""
        if not self.has_dem:
            raise SceneError(self.origin, "dem", "a model-only scene has no DEM set-up")
        return setup_digest_of(self.data)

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



def setup_digest_of(data: Mapping[str, Any]) -> str:
    """Fingerprint of a resolved DEM scene's set-up (its data, or its written ``scene.yaml``):
    what a set-up effect measured on it depends on.

    The mixture, angle, arrangement, depth and the ``dem`` section at its variant (box, base,
    contact law, start-up shear, sampling), not what only lengthens or repeats the run
    (``t_end``, seeds, ranks, the model restart) nor the model: a recorded DEM scale study
    (``verdicts.recorded_scale_studies``) applies to a scene with the same digest.
    """
    dem = {k: v for k, v in data["dem"].items()
           if k not in (*VARIANTS, "seeds", "mpi_ranks", "restart_model_at", "skip")}
    setup = {"species": data["species"], "theta": data["theta"], "init": data["init"],
             "depth": data["depth"], "kind": data["kind"], "dem": dem}
    return hashlib.sha256(json.dumps(setup, sort_keys=True, default=str).encode()).hexdigest()[:16]


#: ``dem.base_roughness.d``'s keyword for the largest species' diameter (the default)
LARGEST = "largest"


def base_diameter(d: float | str, diameters: Sequence[float]) -> float:
    """A base sphere diameter (d_s): ``d`` itself, or the largest of ``diameters`` for
    :data:`LARGEST` (a scene's ``dem.base_roughness.d``, a study's base)."""
    return float(max(diameters)) if d == LARGEST else float(d)


def resolve_mapping(mapping: Mapping[str, Any], origin: str = "<scene>", variant: str | None = None,
                    base_dir: Path | None = None) -> Scene:
    """Validate one case mapping and return the resolved :class:`Scene`.

    The one validation path of every entry point: the schema (defaults filled), the physical
    checks a schema cannot express (:func:`scene.checks.check_physics`), the parameter set and its values,
    an initial table's columns, bounds, time and inventory, a given flow table's columns, values and
    times (:func:`scene.given_flow.check_given_flow`), and the DEM geometry of both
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
    base = (data.get("dem") or {}).get("base_roughness") or {}
    if base.get("d") == LARGEST:     # the default
        base["d"] = base_diameter(LARGEST, [s["d"] for s in data["species"]])
    check_physics(data, origin)
    if recorded is not None:
        if not isinstance(recorded, dict) or not isinstance(recorded.get("values"), dict):
            raise SceneError(origin, "parameters.values", "a resolved scene's parameters need a 'values' mapping")
        pset = ParameterSet(name=str(recorded.get("set", "recorded")), calibrated=bool(recorded.get("calibrated")),
                            provenance=str(recorded.get("provenance", "")),
                            values=parameter_values(recorded["values"], origin, "parameters.values"))
    else:
        pset = load_parameter_set(data["model"]["parameter_set"], origin, base_dir)
    overridden = tuple(p for p in ALL_PARAMETERS if p in data["model"])
    values = {**pset.values, **{p: float(data["model"][p]) for p in overridden}}
    check_parameters(values, data, origin)
    pset = dataclasses.replace(pset, values=values, overridden=overridden)
    notes = []
    if isinstance(data["init"], dict):
        table = Path(data["init"]["table"])
        if not table.is_absolute() and base_dir is not None:
            table = base_dir / table
        if table.is_dir():
            raise SceneError(origin, "init.table", f"'{table}' is a folder, not a profile table")
        if not table.is_file():
            raise SceneError(origin, "init.table", f"profile table '{table}' does not exist")
        data["init"]["table"] = str(table)
        _, note = check_init_table(data, origin)
        if note:
            notes.append(note)
    # a given flow's table (model.velocity: given), resolved as an init table is
    if data["kind"] != "shear":
        check_given_flow(data, origin, base_dir)
    scene = Scene(data=data, parameters=pset, origin=origin, variant=variant, notes=tuple(notes))
    if scene.kind == "shear":
        return scene
    if scene.has_dem:
        check_dem_geometry(data, origin)
    if scene.has_dem and not data["dem"]["small"]["skip"]:
        small = dict(data, **{"depth": data["dem"]["small"]["depth"], "t_end": data["dem"]["small"]["t_end"]})
        check_dem_geometry(dict(small, dem=dict(data["dem"], base=data["dem"]["small"]["base"])), origin,
                            prefix="dem.small.")
    return scene
