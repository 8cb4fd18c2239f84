"""DEM stage: a LAMMPS run directory -> checked frames -> depth profiles and time series.

- :mod:`analysis.dem.runs`: the checks a DEM run directory passes before it is analysed
- :mod:`analysis.dem.binning`: exact sphere volumes in depth slabs, frames in time windows
- :mod:`analysis.dem.observables`: ``y_com``, ``v_avg``, ``phi_avg``, ``h`` from profiles
- :mod:`analysis.dem.tables`: a run directory -> ``timeseries.csv``, ``profiles.csv`` (seeds: mean, sd)
- :mod:`analysis.dem.spanwise`: z-slice profiles, f_i(y, z) maps, the z-variation scalar
- :mod:`analysis.dem.synthetic`: synthetic dumps and run directories for tests and benchmarks
"""
