"""The steady-flow window of the mu(I) chute: where a scene's model can run at all.

One owner for the model (``continuum`` refuses through it before integrating) and for every
entry point's validation (:func:`check_model_run`), so that ``snakemake -n`` refuses what
``python -m continuum`` refuses, with the same message.
"""

from __future__ import annotations

import math
from typing import Mapping

from .checks import MIN_DEPTH_DIAMETERS
from .errors import SceneError


def stress_ratio(theta: float, a: float) -> float:
    """Steady friction the chute demands: ``tan(theta) / (1 - a tan(theta))`` (theta in rad)."""
    t = math.tan(theta)
    return t / (1.0 - a * t)


def steady_flow_window(theta: float, params: Mapping[str, float]) -> tuple[str, float]:
    """Where ``theta`` (rad) lies relative to ``mu_s < tan/(1 - a tan) < mu_m``.

    Returns ``(state, ratio)`` with state ``"steady"``, ``"static"`` (never starts) or
    ``"accelerating"`` (no steady state).
    """
    ratio = stress_ratio(theta, params["a"])
    if ratio <= params["mu_s"]:
        return "static", ratio
    if ratio >= params["mu_m"]:
        return "accelerating", ratio
    return "steady", ratio


def flow_window_refusal(scene) -> str | None:
    """Why the model of ``scene`` cannot run at its angle, or None (inside the window, or
    accelerating when ``model.allow_accelerating`` asks for it)."""
    state, ratio = steady_flow_window(scene.theta, scene.params)
    p = scene.params
    window = f"mu_s = {p['mu_s']:.4g} < tan(theta)/(1 - a tan(theta)) = {ratio:.4g} < mu_m = {p['mu_m']:.4g}"
    if state == "static":
        return (f"theta = {scene.theta_deg} deg is below the steady-flow window ({window} fails): "
                f"the layer never starts to flow")
    if state == "accelerating" and not scene.model["allow_accelerating"]:
        return (f"theta = {scene.theta_deg} deg is above the steady-flow window ({window} fails): the flow "
                f"accelerates without bound. Set model.allow_accelerating: true to run it to t_end anyway")
    if state == "accelerating" and scene.model["velocity"] == "steady":
        return f"a prescribed steady velocity needs a steady state ({window} fails)"
    return None


def check_model_run(scene, h_min: float | None = None, h_min_field: str = "--h-min") -> None:
    """Refuse a scene whose model cannot run: outside the steady-flow window (field ``theta``),
    or a depth at rest ``h_min`` (e.g. matched to a DEM layer) thinner than a few grains.

    Every entry point that runs the model calls it (the continuum command line, the workflow
    at DAG time); a DEM-only use of a scene (the deck) does not need it.
    """
    if scene.kind == "shear":
        raise SceneError(scene.origin, "kind", "a shear cell is DEM only (python -m lammps_inputs); the model runs chutes")
    if scene.kind != "chute":
        return
    reason = flow_window_refusal(scene)
    if reason:
        raise SceneError(scene.origin, "model.velocity" if reason.startswith("a prescribed") else "theta", reason)
    if h_min is not None:
        dmax = max(scene.diameters)
        if not (math.isfinite(h_min) and h_min >= MIN_DEPTH_DIAMETERS * dmax):
            raise SceneError("<command line>", h_min_field,
                             f"{h_min:g} is thinner than {MIN_DEPTH_DIAMETERS:g} largest diameters "
                             f"({MIN_DEPTH_DIAMETERS * dmax:g} d_s)")
