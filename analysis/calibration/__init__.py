"""Calibration stage: the model's rheology fitted to the workbench's own DEM.

- :mod:`analysis.calibration.stress`: per-bin stress tensors of a run's dumps
- :mod:`analysis.calibration.rheology`: steady bulk states of calibration chutes, the mu(I),
  phi(I) and pressure-ratio fits, the parameter set they give
- :mod:`analysis.calibration.shear`: the same from plane-shear cells (walls, Lees-Edwards)
- :mod:`analysis.calibration.figures`: the calibration's figures
"""
