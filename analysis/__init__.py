"""Analysis: everything between raw DEM (and model) output and a published figure.

- :mod:`analysis.dump`: streaming reader of LAMMPS ``dump custom`` files (plain, gzipped)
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
from .dump import DumpError, Frame, dump_files, iter_frames, iter_run_frames, read_frames
from .observables import bulk_band, layer_height, phi_bulk, profile_observables, v_avg, y_com

__all__ = [
    "Bins", "cap_volume", "slab_volume", "slab_volumes",
    "DumpError", "Frame", "dump_files", "iter_frames", "iter_run_frames", "read_frames",
    "bulk_band", "layer_height", "phi_bulk", "profile_observables", "v_avg", "y_com",
]
