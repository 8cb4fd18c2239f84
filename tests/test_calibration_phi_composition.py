"""The composition-dependent phi_max option of the model (beyond the paper)."""

import numpy as np
import pytest

from continuum import run
from scene import SceneError, load_scene

BINARY = [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]
MONO = [{"name": "S", "d": 1.0, "fraction": 1.0}]
PARAMS = {"parameter_set": "default", "numerics": {"cells": 24}}


def model(species, **extra):
    return run(load_scene({"name": "pc", "species": species, "theta": 25, "depth": 12, "t_end": 40,
                           "model": {**PARAMS, **extra}}))


def test_chi_zero_or_one_size_changes_nothing_and_mixing_packs_denser():
    plain = model(BINARY)
    zero = model(BINARY, phi_composition=True, chi_phi=0.0)
    np.testing.assert_allclose(zero.phi, plain.phi, rtol=1e-6)
    np.testing.assert_allclose(zero.y_com(), plain.y_com(), rtol=1e-6)
    mono_plain, mono = model(MONO), model(MONO, phi_composition=True, chi_phi=0.4)
    np.testing.assert_allclose(mono.phi, mono_plain.phi, rtol=1e-6)
    dense = model(BINARY, phi_composition=True, chi_phi=0.4)
    # a 50/50 2:1 mixture at the start: phi_max + 0.4/8 = phi_max + 0.05 where it is still mixed
    bulk = slice(8, 16)
    assert dense.phi[1, bulk].mean() == pytest.approx(plain.phi[1, bulk].mean() + 0.05, abs=0.01)
    assert dense.h[-1] < plain.h[-1]                     # the same material packs into a thinner layer
    # the material is conserved: h_min phi_max = int phi dy
    for r in (plain, dense):
        np.testing.assert_allclose((r.phi * r.widths).sum(axis=1) * r.h, 12 * 0.6, rtol=1e-6)


def test_phi_composition_needs_the_solved_dilatant_flow():
    with pytest.raises(SceneError, match="phi_composition"):
        load_scene({"name": "pc", "species": BINARY, "theta": 25, "depth": 12, "t_end": 40,
                    "model": {**PARAMS, "phi_composition": True, "dilatancy": False}})
