"""Analysis: everything between raw DEM (and model) output and a published figure, by stage.

- dumps are read by :mod:`scene.dump` (one reader for the deck's files, shared with ``lammps_inputs``)
- :mod:`analysis.dem`: DEM run directories -> checked, binned profiles and time series
- :mod:`analysis.calibration`: the model's rheology fitted to the workbench's own DEM
- :mod:`analysis.compare`: model at the DEM's bins and times, error tables, summary over scenes
- :mod:`analysis.accuracy`: the error budget (DEM scale, seeds, base roughness, numerics)
- :mod:`analysis.verdicts`: each comparison read against its error budget, the verdict report
- :mod:`analysis.figures`: the paper's figures and the style every figure shares (PNG and PDF)

Command line: ``python -m analysis {dem,compare,summary,figures,alpha-map} ...``.
"""

from .dem.binning import Bins, cap_volume, slab_volume, slab_volumes
from .dem.observables import bulk_band, layer_height, phi_bulk, profile_observables, v_avg, y_com

__all__ = [
    "Bins", "cap_volume", "slab_volume", "slab_volumes",
    "bulk_band", "layer_height", "phi_bulk", "profile_observables", "v_avg", "y_com",
]
