"""Observables of docs/model.md from depth profiles (y_com, v_avg, phi_avg, h, the bulk band).

One implementation serves the model and the DEM: :mod:`scene.observables` (the bottom
package, so that ``continuum`` can use it too); this module is the analysis side's name for
it, kept for its callers. Definitions: see :mod:`scene.observables`.
"""

from __future__ import annotations

from scene.observables import (  # noqa: F401
    BAND_DIAMETERS,
    SURFACE_FRACTION,
    bulk_band,
    cell_widths,
    layer_height,
    phi_bulk,
    phi_bulk_profiles,
    profile_observables,
    v_avg,
    v_avg_profiles,
    y_com,
    y_com_profiles,
)
