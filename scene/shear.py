"""The plane-shear cell of a ``kind: shear`` scene: its checks and the numbers derived from it.

A shear scene (``scene.schema.yaml``, field ``shear``) is a DEM cell, periodic in x and z,
without gravity, between two rough walls of frozen spheres: the bottom wall fixed, the top
wall free in y under the constant normal load ``P`` and moved in x at the imposed velocity
``V`` (given, or from a target inertial number); or (``boundaries: lees-edwards``) a cell
periodic in all three directions, sheared homogeneously at ``gammadot = V / gap`` by the box's
tilt, its height under a barostat holding ``sigma_yy = P``. Units as everywhere: lengths in d_s, time in
sqrt(d_s/g), stress in rho_p g d_s (rho_p = 1), velocity in sqrt(g d_s).

Everything here is a pure function of the resolved mapping; :func:`check_shear` is called by
:func:`scene.case.resolve_mapping`, so every entry point refuses a bad shear cell before
anything runs (one line ``file: field: reason``).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping

from .errors import SceneError
from .granular import inertial_number, mixture_diameter, shear_rate_of_inertial_number

#: the gap holds at least this many largest diameters (a bulk between the wall bands)
MIN_GAP_DIAMETERS = 4.0
#: the box is at least this many largest diameters wide in x and z
MIN_BOX_DIAMETERS = 4.0
#: fields of a chute that mean nothing to a shear cell (refused, naming them)
CHUTE_ONLY_FIELDS = ("theta", "depth")


def wall_velocity(target_I: float, pressure: float, gap: float, d_mix: float) -> float:
    """Top-wall velocity (sqrt(g d_s)) that shears a gap at ``I``: ``V = gammadot(I) gap``.

    Parameters
    ----------
    target_I : float
        Target inertial number (:func:`scene.granular.inertial_number`).
    pressure : float
        Normal load, rho_p g d_s (rho_p = 1).
    gap : float
        Gap between the wall surfaces, d_s.
    d_mix : float
        Mean diameter the inertial number is built on (:func:`scene.granular.mixture_diameter`), d_s.
    """
    return float(shear_rate_of_inertial_number(target_I, d_mix, pressure) * gap)


def sheared_time(velocity: float, gap: float, strain: float, t_min: float) -> float:
    """Duration of the sheared stage: ``strain gap / V``, at least ``t_min`` (sqrt(d_s/g))."""
    return float(max(t_min, strain * gap / velocity))


@dataclasses.dataclass(frozen=True)
class ShearCell:
    """Typed view of a resolved ``shear`` mapping and what follows from it (module doc)."""

    pressure: float
    gap: float
    box: tuple[float, float]
    velocity: float               # imposed top-wall velocity, sqrt(g d_s)
    target_I: float               # the I that velocity aims at (nominal gap, no slip)
    strain: float
    t_end: float                  # sheared stage
    t_compress: float
    frames: int
    wall_d: float
    roughness: float
    boundaries: str = "walls"     # or "lees-edwards" (the scene schema's shear.boundaries)

    @property
    def lees_edwards(self) -> bool:
        return self.boundaries == "lees-edwards"

    @property
    def shear_rate(self) -> float:
        """Imposed shear rate ``V / gap`` (1/sqrt(d_s/g)): exact in a Lees-Edwards cell."""
        return self.velocity / self.gap

    @property
    def dump_interval(self) -> float:
        return self.t_end / self.frames

    @classmethod
    def from_data(cls, data: Mapping[str, Any]) -> "ShearCell":
        s = data["shear"]
        d_mix = float(mixture_diameter([x["fraction"] for x in data["species"]], [x["d"] for x in data["species"]]))
        if s["wall_velocity"] is not None:
            v = float(s["wall_velocity"])
            target = float(inertial_number(v / s["gap"], d_mix, s["pressure"]))
        else:
            target = float(s["inertial_number"])
            v = wall_velocity(target, s["pressure"], s["gap"], d_mix)
        return cls(pressure=float(s["pressure"]), gap=float(s["gap"]),
                   box=(float(s["box"][0]), float(s["box"][1])), velocity=v, target_I=target,
                   strain=float(s["strain"]), t_end=sheared_time(v, s["gap"], s["strain"], s["t_min"]),
                   t_compress=float(s["t_compress"]), frames=int(s["frames"]),
                   wall_d=float(s["walls"]["d"]) if s["walls"] else 1.0,
                   roughness=float(s["walls"]["roughness"]) if s["walls"] else 0.0,
                   boundaries=str(s.get("boundaries", "walls")))


def check_shear(data: dict, origin: str) -> None:
    """Refuse a shear cell that cannot run; fills ``t_end`` (the sheared stage) into ``data``.

    Raises
    ------
    scene.SceneError
        Naming the innermost field: chute-only fields, no ``dem`` section, a pressure, gap,
        box, velocity or strain that is not positive, a gap or box too small for the largest
        sphere, no walls, both or neither of ``inertial_number`` and ``wall_velocity``, a run
        longer than ``t_max``.
    """
    for key in CHUTE_ONLY_FIELDS:
        if key in data:
            raise SceneError(origin, key, "a shear cell has no " + (
                "inclination (no gravity)" if key == "theta" else "layer depth (use shear.gap)"))
    if data.get("dem") is None:
        raise SceneError(origin, "dem", "a shear cell is a DEM scene: give `dem: {}` (contact law, sampling)")
    s = data["shear"]
    dmax = max(x["d"] for x in data["species"])
    if not s["pressure"] > 0:
        raise SceneError(origin, "shear.pressure", f"the normal load must be positive (compressive), got {s['pressure']:g}")
    if not s["gap"] > 0:
        raise SceneError(origin, "shear.gap", f"must be positive, got {s['gap']:g}")
    if s["gap"] < MIN_GAP_DIAMETERS * dmax:
        raise SceneError(origin, "shear.gap", f"{s['gap']:g} is narrower than {MIN_GAP_DIAMETERS:g} largest diameters "
                                              f"({MIN_GAP_DIAMETERS * dmax:g} d_s): no bulk between the walls")
    for k, width in enumerate(s["box"]):
        if width < MIN_BOX_DIAMETERS * dmax:
            raise SceneError(origin, f"shear.box[{k}]", f"{width:g} is narrower than {MIN_BOX_DIAMETERS:g} largest "
                                                        f"diameters ({MIN_BOX_DIAMETERS * dmax:g} d_s)")
    if s.get("boundaries", "walls") == "walls":     # a Lees-Edwards cell has no walls to check
        if s["walls"] is None:
            raise SceneError(origin, "shear.walls", "a shear cell between walls needs its two rough walls "
                                                    "(give `walls: {}`, or `boundaries: lees-edwards`)")
        walls = s["walls"]
        if not walls["d"] > 0:
            raise SceneError(origin, "shear.walls.d", f"must be positive, got {walls['d']:g}")
        if walls["d"] > min(s["box"]) / 4:
            raise SceneError(origin, "shear.walls.d", f"{walls['d']:g} is wider than a quarter of the box")
        if not 0 <= walls["roughness"] <= 1:
            raise SceneError(origin, "shear.walls.roughness",
                             f"must lie in [0, 1] wall diameters, got {walls['roughness']:g}")
    given = [k for k in ("inertial_number", "wall_velocity") if s[k] is not None]
    if len(given) != 1:
        raise SceneError(origin, "shear.inertial_number",
                         "give exactly one of inertial_number and wall_velocity" + (", not both" if given else ""))
    if not s[given[0]] > 0:
        raise SceneError(origin, f"shear.{given[0]}", f"must be positive, got {s[given[0]]:g}")
    for key in ("strain", "t_min", "t_max", "t_compress"):
        if not s[key] > 0:
            raise SceneError(origin, f"shear.{key}", f"must be positive, got {s[key]:g}")
    if s["frames"] < 8:
        raise SceneError(origin, "shear.frames", f"at least 8 frames (a steady window needs several), got {s['frames']}")
    s["frames"] = int(s["frames"])
    cell = ShearCell.from_data(data)
    if cell.t_end > s["t_max"]:
        raise SceneError(origin, f"shear.{given[0]}",
                         f"{s[given[0]]:g} needs {cell.t_end:.4g} time units for strain {s['strain']:g}, more than "
                         f"shear.t_max = {s['t_max']:g}")
    # t_end is derived; a resolved scene carries it back (then it must be the same)
    if "t_end" in data and not math.isclose(float(data["t_end"]), cell.t_end, rel_tol=1e-9):
        raise SceneError(origin, "t_end", f"a shear cell's sheared stage follows from shear.strain ({cell.t_end:.6g}), "
                                          f"not {data['t_end']!r}: leave t_end out")
    data["t_end"] = cell.t_end
