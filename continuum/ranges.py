"""The range of values the model's numerics take: extreme but valid scene values refused in one line.

A scene may give any positive coefficient and any angle in the flow window; double precision and
BDF cannot take all of them (a drag coefficient of 1e-300 makes the segregation velocity 1e299,
a regularisation of 1e-300 divides by zero, a step cap of 1e-300 asks for 1e303 steps).
:func:`check_numerical_range` refuses such a scene before anything runs, naming the value:
``file: field: reason`` (a :class:`scene.SceneError`; the command line names its ``--set``).
The bounds are where the model was tried (2026-12-23, tern-1.5 from the command line, each
value alone), not physics: the values at the bounds ran.
"""

from __future__ import annotations

import math

import numpy as np

from scene import ALL_PARAMETERS, SceneError
from scene.defaults import schema_default
from scene.given_flow import run_start

from .initial import initial_fractions
from .system import build_system

#: positive model coefficients (units of d_s, g and rho_p: values of order 0.01-10) within
#: [1/PARAMETER_SPAN, PARAMETER_SPAN] (each ran at both ends), save those in PARAMETER_BOUNDS;
#: zero stays allowed where the scene checks allow it
PARAMETER_SPAN = 1e12
#: b = 1e12 failed at t = 2060 (BDF's step underflowed), 1e6 ran
PARAMETER_BOUNDS = {"b": (1e-12, 1e6)}
#: largest entry of the banded Jacobian at the start, per sqrt(d_s/g) (the default scenes: ~4e8,
#: from the yield regularisation of the stress)
RATE_LIMIT = 1e20
#: most BDF steps a step cap may ask for (t_end / max_step)
MAX_CAPPED_STEPS = 2e4
NUMERICS_RANGES = {
    # field: (lowest, highest, what lies beyond)
    "model.numerics.rtol": (1e-10, None, "1e-300 failed at the start: BDF's steps meet the round-off of t"),
    "model.numerics.atol": (1e-14, None, "the error test asks for less than the round-off of the state"),
    "model.numerics.surface_refinement": (None, 64.0, "1000 did not finish in 100 s"),
    "model.shear_rate_regularisation": (1e-7, 1e-1, "1e-8 did not finish in 100 s, 1e-300 divides by zero"),
    "t_end": (None, 1e8, "1e300 failed: the time steps meet the round-off of t"),
    "depth": (None, 1e6, "1e300: the overburden pressure overflows the closures"),
}


def _field_value(scene, field: str):
    node = scene.data
    for part in field.split("."):
        node = node[part]
    return float(node)


def parameter_field(scene, name: str) -> str:
    """Where a parameter's value comes from: ``model.<name>`` if the scene gives it, else the parameter set."""
    return f"model.{name}" if name in scene.parameters.overridden else f"parameter set {scene.parameters.name}: {name}"


def check_numerical_range(scene, system=None, y0=None) -> None:
    """Refuse a chute scene with a value the numerics cannot take (see the module docstring).

    Parameters
    ----------
    scene : scene.Scene
    system, y0 : continuum.system.System and its initial state, optional
        Built here when not given; the start's Jacobian must be finite and below :data:`RATE_LIMIT`.

    Raises
    ------
    scene.SceneError
        ``scene.origin``, the field, and the range it left.
    """
    if scene.kind != "chute":
        return
    for field, (low, high, why) in NUMERICS_RANGES.items():
        value = _field_value(scene, field)
        if (low is not None and value < low) or (high is not None and value > high):
            bound = f">= {low:g}" if low is not None and value < low else f"<= {high:g}"
            raise SceneError(scene.origin, field, f"{value:g} is out of the range the numerics take ({bound}: {why})")
    num = scene.model["numerics"]
    if num["max_step"] > 0 and scene.t_end / num["max_step"] > MAX_CAPPED_STEPS:
        raise SceneError(scene.origin, "model.numerics.max_step",
                         f"{num['max_step']:g} asks for {scene.t_end / num['max_step']:.3g} steps to t_end = "
                         f"{scene.t_end:g}: out of the range the numerics take (at most {MAX_CAPPED_STEPS:g} steps)")
    params = scene.params
    lift = scene.model["lift"]
    coefficients = [(parameter_field(scene, p), params[p]) for p in ALL_PARAMETERS if p in params]
    if lift["enabled"]:
        coefficients += [(f"model.lift.{k}", float(lift[k])) for k in ("A", "B")]
    for field, value in coefficients:
        low, high = PARAMETER_BOUNDS.get(field.rsplit(".", 1)[-1].rsplit(" ", 1)[-1], (1.0 / PARAMETER_SPAN, PARAMETER_SPAN))
        if value != 0.0 and not low <= abs(value) <= high:
            raise SceneError(scene.origin, field, f"{value:g} is out of the range the numerics take "
                             f"(|value| in [{low:g}, {high:g}], or 0)")
    if system is None:
        system = build_system(scene)
        f0, v0 = initial_fractions(scene.init, system.grid, system.diameters, scene.fractions, scene.species_names)
        y0 = system.pack(f0, scene.start_shear * system.grid.centres if v0 is None else v0)
    # the start's time: a given flow's fields depend on it
    t0 = run_start(scene.data)
    with np.errstate(all="ignore"):
        rates = system.rhs(y0, **system.time_keywords(t0))
        entries = system.colouring.values(y0, t=t0)
    largest = float(np.max(np.abs(entries))) if np.all(np.isfinite(entries)) and np.all(np.isfinite(rates)) else math.inf
    if largest > RATE_LIMIT:
        # the likely cause: the value farthest (in decades) from its usual size, order one for the
        # coefficients, the schema's default for the regularisation
        usual = [(field, value, 1.0) for field, value in coefficients]
        usual.append(("model.shear_rate_regularisation", scene.model["shear_rate_regularisation"],
                      float(schema_default("model.shear_rate_regularisation"))))
        field, value, _ = max(usual, key=lambda fvu: abs(math.log10(abs(fvu[1]) / fvu[2])) if fvu[1] else 0.0)
        raise SceneError(scene.origin, field, f"{value:g} makes the model's fastest rate at the start "
                         f"{largest:.3g} per sqrt(d_s/g), out of the range the numerics take (at most {RATE_LIMIT:g})")
