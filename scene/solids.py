"""Solid volumes of spheres and layers: one definition for the deck, the analysis and the model.

Units: lengths in d_s. The DEM's amount of material is its *solid depth*, the flowing solid
volume per base area (d_s); the model's is its depth at rest ``h_min``, the layer height at
``phi_max``. A model matched to a DEM run holds the same solid depth.
"""

from __future__ import annotations

import math

import numpy as np


def sphere_volume(d):
    """Volume of spheres of diameter ``d`` (d_s^3): ``pi d^3 / 6`` (float or array)."""
    return math.pi * np.asarray(d, dtype=float) ** 3 / 6.0 if np.ndim(d) else math.pi * float(d) ** 3 / 6.0


def solid_depth(solid_volume: float, base_area: float) -> float:
    """Solid depth (d_s): solid volume (d_s^3) over the base area (d_s^2)."""
    return float(solid_volume) / float(base_area)


def depth_at_rest(solid_depth_value: float, phi_max: float) -> float:
    """The model's depth at rest ``h_min`` holding a solid depth: ``solid_depth / phi_max``."""
    return float(solid_depth_value) / float(phi_max)


def solid_depth_at_rest(depth: float, phi_max: float) -> float:
    """Solid depth of a layer of depth ``depth`` at ``phi_max`` (inverse of :func:`depth_at_rest`)."""
    return float(depth) * float(phi_max)
