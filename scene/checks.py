"""The checks of a scene that a schema cannot express: physics (species, angle, depth,
model switches, parameter values) and the DEM settings and geometry of both variants."""

from __future__ import annotations

import math
from typing import Any, Mapping

from .errors import SceneError
from .shear import check_shear

#: ``dem.restart_model_at``'s keyword for the DEM's own well-mixed point: the restart time is the
#: DEM seed mean's (analysis.dem.tables.well_mixed_time), known only once the DEM has run
WELL_MIXED = "well_mixed"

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


def check_physics(data: dict, origin: str) -> None:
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
    if (model["velocity"] == "given") != (model["given_flow"] is not None):
        raise SceneError(origin, "model.given_flow",
                         "velocity: given needs a flow table (a CSV with t, y, phi, v, h)" if model["velocity"] == "given"
                         else f"a flow table is read only with velocity: given (this scene's velocity is "
                              f"{model['velocity']}): set velocity: given or leave given_flow out")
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
    late = [t for t in out["profile_times"] if t > t_end]
    if late:
        raise SceneError(origin, "output.profile_times", f"times {late} lie beyond t_end = {t_end:g}: the run "
                         "cannot write them")
    dt = out["timeseries_dt"]
    if dt < 0:
        raise SceneError(origin, "output.timeseries_dt", f"must be >= 0 (0: t_end/500), got {dt}")
    if dt > t_end:
        raise SceneError(origin, "output.timeseries_dt", f"{dt:g} is longer than the run (t_end = {t_end:g}): "
                         "the table would hold its first row only")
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
        if at is not None and at != WELL_MIXED and not 0 < at < t_end:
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


def check_dem_run(scene) -> None:
    """The DEM run of a scene at its variant (box, depth, and sampling against its duration);
    :meth:`Scene.at_variant` and the deck (``lammps_inputs.layout.check_scene``) call it."""
    check_dem_geometry(scene.data, scene.origin, prefix="dem.small." if scene.variant == "small" else "dem.",
                        timing=True)


def check_dem_geometry(data: Mapping[str, Any], origin: str, prefix: str = "dem.", timing: bool = False) -> None:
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


def check_parameters(values: Mapping[str, float], data: Mapping[str, Any], origin: str) -> None:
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
