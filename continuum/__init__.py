"""Continuum model of Kumawat & Tripathi: N-species size segregation coupled to mu(I) rheology.

- :mod:`continuum.closures`: the model's closures (segregation, diffusion, rheology), pure functions
- :mod:`continuum.grid`, :mod:`continuum.system`: the finite-volume discretisation
- :mod:`continuum.solver`: time integration, outputs (``run``, ``write_outputs``)
- ``python -m continuum SCENE.yaml -o DIR``: the command
"""

from .solver import IntegrationError, ModelError, Result, run, write_outputs

__all__ = ["IntegrationError", "ModelError", "Result", "run", "write_outputs"]
