"""Calibration stage: the model's rheology fitted to the workbench's own DEM.

- :mod:`analysis.calibration.stress`: per-bin stress tensors of a run's dumps
- :mod:`analysis.calibration.settings`: how calibration runs are judged (the config's defaults)
- :mod:`analysis.calibration.bulk`: steady and bulk states of calibration runs, their points and files
- :mod:`analysis.calibration.rheology`: the mu(I), phi(I) and pressure-ratio fits, the parameter set
- :mod:`analysis.calibration.drag`: the drag coefficient c and chi_phi from the mixtures
- :mod:`analysis.calibration.phi_composition`: both packing models of a case against the DEM
- :mod:`analysis.calibration.shear`: the same from plane-shear cells (walls, Lees-Edwards)
- :mod:`analysis.calibration.figures`: the calibration's figures
"""
