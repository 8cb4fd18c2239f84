"""The mixture diameter and the inertial number: their one owner.

They sit in the bottom package because the scene itself needs them (a shear cell's wall
velocity from its target inertial number, :mod:`scene.shear`) and ``scene`` imports nothing
above it; the model's closures (:mod:`continuum.closures`) take them from here, and everything
else calls them through the closures.

Units: lengths in d_s, time in sqrt(d_s/g), stress in rho_p g d_s (g = rho_p = 1).
"""

from __future__ import annotations

import numpy as np


def mixture_diameter(f, diameters, species_axis: int = 0) -> np.ndarray:
    """Volume-fraction weighted diameter ``d_mix = sum_i f_i d_i``.

    ``species_axis``: 0 (species first, ``f`` of shape ``(N, ...)``) or -2 (a solver's
    ``(..., N, cells)`` arrays).
    """
    d = np.asarray(diameters, dtype=float)
    if species_axis == -2:
        return np.matmul(d, f)
    return np.tensordot(d, np.asarray(f, dtype=float), axes=1)


def inertial_number(shear_rate, d_mix, pressure):
    """``I = |gammadot| d_mix / sqrt(P/rho_p)``; infinite where P = 0 and the material shears.

    No ``np.errstate`` here (it costs more than the arithmetic on the solver's hot path): at
    P = 0 numpy warns of the division.
    """
    return np.abs(shear_rate) * d_mix / np.sqrt(pressure)


def shear_rate_of_inertial_number(I, d_mix, pressure):
    """Inverse of :func:`inertial_number`: ``|gammadot| = I sqrt(P/rho_p) / d_mix``."""
    return I * np.sqrt(pressure) / d_mix
