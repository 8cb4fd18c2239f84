"""Analysis: everything between raw DEM (and model) output and a published figure.

- dumps are read by :mod:`scene.dump` (one reader for the deck's files, shared with ``lammps_inputs``)
- :mod:`analysis.runs`: the checks a DEM run directory passes before it is analysed
- :mod:`analysis.binning`: exact sphere volumes in depth slabs
- :mod:`analysis.observables`: ``y_com``, ``v_avg``, ``phi_avg``, ``h`` from profiles
- :mod:`analysis.dem`: a DEM run directory -> ``timeseries.csv``, ``profiles.csv`` (seeds: mean, sd)
- :mod:`analysis.spanwise`: z-slice profiles, f_i(y, z) maps, the z-variation scalar
- :mod:`analysis.compare`: model at the DEM's bins and times, error tables, summary over scenes
- :mod:`analysis.figures`: the paper's figures (PNG and PDF)
- :mod:`analysis.synthetic`: synthetic dumps and run directories for tests and benchmarks

Command line: ``python -m analysis {dem,compare,summary,figures,alpha-map} ...``.
"""

from .binning import Bins, cap_volume, slab_volume, slab_volumes
from .observables import bulk_band, layer_height, phi_bulk, profile_observables, v_avg, y_com

__all__ = [
    "Bins", "cap_volume", "slab_volume", "slab_volumes",
    "bulk_band", "layer_height", "phi_bulk", "profile_observables", "v_avg", "y_com",
]
