"""The Newton matrix with the dilatancy's coupling (``model.numerics.dilatancy_jacobian: exact``):
the bordered linear algebra, its equality with the dense exact Jacobian, scipy's BDF taking it
(:class:`continuum.newton.BandedBDF`), and the same solution as the frozen matrix."""

from pathlib import Path

import numpy as np
import pytest
from scipy import sparse

from continuum import IntegrationError, newton, run
from continuum.solver import BandedBDF, SparseBDF
from continuum.system import build_system
from scene import read_scene_file

FAST = Path(__file__).resolve().parents[1] / "config" / "scenes" / "tern-1.5-30.yaml"


def fast_scene(cells=32, t_end=300.0, dilatancy_jacobian="frozen", model=None, **numerics):
    """tern-1.5-30 (30 deg: a fast, dilated flow) on a coarse grid (the file's other numerics)."""
    numerics = {"cells": cells, "dilatancy_jacobian": dilatancy_jacobian, **numerics}
    return read_scene_file(FAST, overrides={"t_end": t_end, "output": {"profile_times": [0, t_end]},
                                            "model": {**(model or {}), "numerics": numerics}})[0]


def flowing_state(system, scene):
    """The state at the scene's end (phi above its floor in every cell: the coupling is live)."""
    result = run(scene)
    return system.pack(result.f[-1], result.v[-1])


def dense_jacobian(system, y):
    """Every column by its own difference of the full RHS (h and P follow the state)."""
    n = y.size
    step = 1e-7 * np.maximum(1e-3, np.abs(y))
    Y = np.repeat(y[None], n + 1, axis=0)
    Y[np.arange(n), np.arange(n)] += step
    F = system.rhs(Y)
    return ((F[:-1] - F[-1]) / step[:, None]).T


def test_the_bordered_solve_is_the_schur_complement_of_a_dense_one():
    rng = np.random.default_rng(4)
    m, state = 12, np.array([0, 1, 3, 4, 6, 7, 9, 10])           # auxiliary unknowns at 2, 5, 8, 11
    band = lambda a: np.triu(np.tril(a, 3), -3)                  # noqa: E731
    A0 = band(rng.standard_normal((m, m)))
    A0[state] = 0.0
    A0[state, state] = 1.0
    A1 = np.zeros((m, m))
    A1[state] = band(rng.standard_normal((m, m)))[state]
    u0, u1 = rng.standard_normal(m), rng.standard_normal(m)
    u0[state], u1[np.setdiff1d(np.arange(m), state)] = 0.0, 0.0
    pattern = sparse.csc_matrix(band(np.ones((m, m))))
    rows, cols = pattern.nonzero()
    order = np.lexsort((rows, cols))
    lin = newton.BorderedLinearisation(pattern=pattern, a0=A0[rows[order], cols[order]], a1=A1[rows[order], cols[order]],
                                    u0=u0, u1=u1, border_index=5, border_value=0.7, state_index=state)
    matrix = newton.BorderedIterationMatrix(lin)
    b = rng.standard_normal(state.size)
    for c in (0.01, 1.0, 30.0):
        full = np.zeros((m + 1, m + 1))
        full[:m, :m] = A0 - c * A1
        full[:m, m] = u0 - c * u1
        full[m, 5], full[m, m] = 0.7, 1.0
        rhs = np.zeros(m + 1)
        rhs[state] = b
        expected = np.linalg.solve(full, rhs)[state]
        np.testing.assert_allclose(matrix.solve(matrix.factor(c * lin), b), expected, rtol=1e-11, atol=1e-12)


@pytest.mark.parametrize("model, numerics", [({}, {}), ({"evolve": ["L", "S"]}, {"face_order": 2}),
                                             ({"phi_composition": True}, {"face_order": 2, "cells": 24})])
def test_the_bordered_newton_matrix_is_the_dense_exact_one(model, numerics):
    # the file's fourth-order exchanges (a five-cell stencil), the N-1 form, phi_max of the composition
    sc = fast_scene(model=model, **numerics)
    system = build_system(sc)
    y = flowing_state(system, sc)
    f, v = system.unpack(y)
    phi = system.fields(f, v)["phi_c"]
    assert phi.min() > system.field_model.phi_min + 1e-3        # on the dilatancy line: the coupling is live
    exact = dense_jacobian(system, y)
    frozen = system.colouring.matrix(y).toarray()
    lin = system.colouring.bordered(y)
    matrix = newton.BorderedIterationMatrix(lin)
    n = y.size
    b = np.random.default_rng(0).standard_normal(n)
    for c in (0.3, 10.0, 300.0):
        expected = np.linalg.solve(np.eye(n) - c * exact, b)
        scale = np.abs(expected).max()
        bordered = matrix.solve(matrix.factor(c * lin), b)
        frozen_solve = np.linalg.solve(np.eye(n) - c * frozen, b)
        # difference noise only (the dense columns carry the sweeps' tolerance, 1e-9, over steps of 1e-7)
        assert np.abs(bordered - expected).max() < 1e-3 * scale
        assert np.abs(frozen_solve - expected).max() > 1e-2 * scale      # what the frozen matrix misses


def test_the_exact_newton_matrix_changes_the_convergence_not_the_solution():
    tight = {"rtol": 1e-6, "atol": 1e-9}
    frozen = run(fast_scene(cells=48, t_end=600.0, **tight))
    exact = run(fast_scene(cells=48, t_end=600.0, dilatancy_jacobian="exact", **tight))
    assert frozen.stats["jacobian_evaluations"] != exact.stats["jacobian_evaluations"]   # two integrations
    assert np.abs(exact.y_com() - frozen.y_com()).max() < 2e-5
    assert np.abs(exact.h - frozen.h).max() < 1e-5
    for result in (frozen, exact):
        assert result.stats["sum_f_error"] < 1e-12
        assert result.stats["inventory_error"] < 1e-12
        assert min(result.stats["f_min"]) >= 0.0


def test_an_exact_scene_takes_scipys_bdf_with_the_bordered_matrix_and_the_same_solution():
    sc = fast_scene(cells=24, t_end=100.0, dilatancy_jacobian="exact", face_order=2)
    exact, frozen = run(sc), run(sc, integrator=SparseBDF())
    again = run(sc, integrator=BandedBDF())
    assert exact.stats["rhs_evaluations"] == again.stats["rhs_evaluations"]      # the default for this scene
    assert exact.stats["lu_decompositions"] > 0
    assert np.abs(exact.y_com() - frozen.y_com()).max() < 1e-4        # the same solution (3.5e-6 apart)


def test_exact_newton_matrix_is_built_only_for_a_dilatant_layer():
    fixed = read_scene_file(FAST, overrides={"model": {"dilatancy": False, "numerics": {
        "cells": 16, "dilatancy_jacobian": "exact"}}})[0]
    system = build_system(fixed)
    y = system.pack(np.full((3, 16), 1 / 3), np.linspace(0.0, 1.0, 16))
    assert sparse.issparse(system.jacobian(y))                    # h and P fixed: the banded one is exact
