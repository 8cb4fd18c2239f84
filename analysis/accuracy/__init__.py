"""Accuracy stage: the error budget of a comparison (DEM scale, seeds, base roughness, model numerics).

- :mod:`analysis.accuracy.study`: the differences and systematic terms of the accuracy runs
- :mod:`analysis.accuracy.figures`: their figures
"""
