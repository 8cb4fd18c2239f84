"""The integrated system uses the tested closures: face fluxes, fields and strategies."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from continuum import closures, run
from continuum.initial import initial_fractions
from continuum.solver import DenseBDF
from continuum.system import Dilatant, FixedPhi, PrescribedVelocity, build_system
from scene import load_scene

TERN2 = [{"name": n, "d": d, "fraction": x} for n, d, x in (("L", 2.0, 0.3), ("M", 1.5, 0.3), ("S", 1.0, 0.4))]
QUAT = [{"name": n, "d": d, "fraction": x}
        for n, d, x in (("L", 2.0, 0.1), ("Ma", 1.5, 0.05), ("Mb", 1.5, 0.15), ("S", 1.0, 0.7))]


def scene(sp=TERN2, cells=32, t_end=10, **model):
    return load_scene({"name": "t", "species": sp, "theta": 25, "depth": 20, "t_end": t_end,
                       "model": {"parameter_set": "default", "numerics": {"cells": cells}, **model}})


def state(system, profile):
    """A sheared state whose fractions follow ``profile(xi) -> (N, nc)``."""
    xi = system.grid.centres
    f = profile(xi)
    v = 2.0 * (1.0 - (1.0 - xi) ** 1.5)                     # Bagnold-like shear, faster at the top
    return f, v


def closure_fluxes(system, f, fl, sc, with_diffusion=True):
    """Segregation flux of the closures (plus ``-D df/dy``) at the interior faces, (N, nc-1), with the
    pressure the Peclet numbers take (``Geometry.peclet_pressure_factor``: 1/P integrated between centres)."""
    f_face = 0.5 * (f[:, 1:] + f[:, :-1])
    rate, mu = fl["rate"][1:], fl["mu"][1:]
    P = fl["P_f"][1:-1] * system.transport.geometry.peclet_pressure_factor
    lift = sc.model["lift"] if sc.model["lift"]["enabled"] else None
    J = closures.segregation_flux(f_face, system.diameters, fl["phi_f"][1:-1], sc.theta, sc.params, rate, mu, P,
                                  lift=lift, groups=system.transport.groups)
    if with_diffusion:
        D = closures.diffusivity(rate, closures.mixture_diameter(f_face, system.diameters), sc.params["b"])
        dy = fl["h"] * system.grid.spacing[1:]
        J = J - D * (f[:, 1:] - f[:, :-1]) / dy
    return J


@pytest.mark.parametrize("sp, model", [(TERN2, {}), (QUAT, {}), (TERN2, {"evolve": ["L", "S"]}),
                                       (TERN2, {"lift": {"enabled": True, "A": 0.6, "B": 0.3}}),
                                       (TERN2, {"dilatancy": False}), (TERN2, {"velocity": "steady"})])
def test_uniform_composition_face_flux_is_the_closure_segregation_flux(sp, model):
    # at uniform f the Scharfetter-Gummel exchange is the closure flux for any Peclet number
    # (B(-x) - B(x) = x) and diffusion vanishes: the integrated flux is segregation_flux itself
    # (at the pressure whose inverse is 1/P averaged between the centres)
    sc = scene(sp=sp, **model)
    system = build_system(sc)
    fractions = np.array(sc.fractions)
    f, v = state(system, lambda xi: np.repeat(fractions[:, None], xi.size, axis=1))
    fl = system.fields(f, v if system.solve_momentum else None)
    J = system.transport.face_fluxes(f, fl)
    expected = closure_fluxes(system, f, fl, sc, with_diffusion=False)
    rows = system.evolved
    assert np.max(np.abs(expected[rows])) > 1e-4                        # segregating
    np.testing.assert_allclose(J[rows, 1:-1], expected[rows], rtol=1e-11, atol=1e-15)
    assert np.all(J[:, 0] == 0) and np.all(J[:, -1] == 0)               # closed base and surface


def test_peclet_pressure_is_the_mean_of_one_over_p_between_centres():
    from continuum.grid import Grid, stretched_grid
    from continuum.system import Geometry

    nc = 40
    uniform = Geometry(Grid(faces=np.linspace(0.0, 1.0, nc + 1))).peclet_pressure_factor
    # the top face: centres half a cell and 1.5 cells below the surface, the face one cell: ln 3
    assert uniform[-1] == pytest.approx(1.0 / np.log(3.0), rel=1e-13)
    # below it the face's P is right to second order: factor - 1 ~ -(dx / (1 - xi))^2 / 12
    depth = 1.0 - np.linspace(0.0, 1.0, nc + 1)[1:-1]
    np.testing.assert_allclose(uniform[:-8] - 1.0, -(1.0 / nc / depth[:-8]) ** 2 / 12, rtol=0.05)
    # on a stretched grid: the centre spacing over the integral of 1/(1 - xi) by quadrature
    geometry = Geometry(stretched_grid(24, 3.0))
    c, faces = geometry.grid.centres, geometry.grid.faces
    for k in (0, 11, 22):
        xi = np.linspace(c[k], c[k + 1], 200001)
        integral = np.trapezoid(1.0 / (1.0 - xi), xi)
        assert geometry.peclet_pressure_factor[k] == pytest.approx((c[k + 1] - c[k]) / integral / (1 - faces[k + 1]),
                                                                   rel=1e-9)


@pytest.mark.parametrize("sp", [TERN2, QUAT])
def test_face_flux_at_vanishing_peclet_is_segregation_plus_diffusion(sp):
    # smooth composition: as the cells shrink (cell Peclet number -> 0), the integrated face
    # flux converges to segregation_flux - D df/dy of the closures, at second order
    n = len(sp)

    def profile(xi):
        weights = np.array([1.0 + 0.5 * np.cos(np.pi * (k + 1) * xi) for k in range(n)])
        return weights / weights.sum(axis=0)

    errors, peclet = [], []
    for cells in (50, 200):
        sc = scene(sp=sp, cells=cells)
        system = build_system(sc)
        f, v = state(system, profile)
        fl = system.fields(f, v)
        J = system.transport.face_fluxes(f, fl)[:, 1:-1]
        expected = closure_fluxes(system, f, fl, sc)
        interior = slice(2, -2)     # the top faces, where P -> 0 and Pe grows, converge last
        errors.append(np.max(np.abs(J[:, interior] - expected[:, interior])) / np.max(np.abs(expected)))
        D = closures.diffusivity(fl["rate"][1:], fl["dmix_f"][1:-1], sc.params["b"])
        A = closures.segregation_prefactor(system.diameters, sc.theta, sc.params["c"], fl["rate"][1:], fl["mu"][1:],
                                           fl["P_f"][1:-1])
        peclet.append(np.median(A.max(axis=0) * fl["h"] * system.grid.spacing[1:] / D))
    assert peclet[1] < peclet[0] / 3.5
    assert errors[1] < 2e-4
    assert errors[0] / errors[1] > 8.0                                 # second order: 16


def test_field_model_is_chosen_once_at_build():
    assert isinstance(build_system(scene()).field_model, Dilatant)
    assert isinstance(build_system(scene(dilatancy=False)).field_model, FixedPhi)
    steady = build_system(scene(velocity="steady"))
    assert isinstance(steady.field_model, PrescribedVelocity) and not steady.solve_momentum


def test_dilatant_fields_satisfy_the_closures():
    # phi = phi(I) of the closures at the faces, P = pressure of the overburden, h holds the material
    sc = scene(cells=40)
    system = build_system(sc)
    f, v = state(system, lambda xi: np.vstack([0.3 + 0.2 * xi, 0.3 + 0 * xi, 0.4 - 0.2 * xi]))
    system = build_system(sc.with_changes(model={**sc.model}))
    fl = system.fields(f, v)
    p = sc.params
    # a fixed point: recomputing phi from the returned I and P changes nothing beyond the sweeps' contraction
    phi_f = closures.phi_of_I(fl["I"], p["phi_max"], p["beta"], sc.model["phi_min"])
    np.testing.assert_allclose(fl["phi_f"][:-1], phi_f, rtol=1e-14)
    solid = fl["h"] * (fl["phi_c"] @ system.grid.widths)
    assert solid == pytest.approx(sc.depth * p["phi_max"], rel=1e-13)
    overburden = fl["h"] * np.cumsum((fl["phi_c"] * system.grid.widths)[::-1])[::-1]
    np.testing.assert_allclose(fl["P_f"][:-1], closures.pressure(sc.theta, p["a"], overburden), rtol=1e-5)
    I = closures.inertial_number(fl["rate"], fl["dmix_f"][:-1], fl["P_f"][:-1])
    np.testing.assert_allclose(fl["I"], I, rtol=1e-14)
    np.testing.assert_allclose(fl["mu"], closures.mu_of_I(I, p["mu_s"], p["mu_m"], p["I0"]), rtol=1e-14)


def test_dense_integration_strategy_solves_the_same_system():
    # the pdepe-style strategy (dense finite-difference Jacobian) reaches the same solution
    sc = scene(cells=16, t_end=100, numerics={"cells": 16, "rtol": 1e-8, "atol": 1e-11})
    banded, dense = run(sc), run(sc, integrator=DenseBDF())
    assert np.max(np.abs(banded.y_com() - dense.y_com())) < 1e-5
    # its dense Jacobians' columns are RHS calls too, and they are counted
    size = build_system(sc).size
    assert dense.stats["rhs_evaluations"] >= dense.stats["jacobian_evaluations"] * size + dense.stats["steps"]


def test_inventory_error_is_measured_against_the_scene_fractions():
    # a state holding 0.5/0.2/0.3 of a scene of 0.3/0.3/0.4: run.json's inventory_error says 0.2
    # (against the scene), inventory_drift 0 (the state does not change in time)
    from types import SimpleNamespace

    from continuum.solver import assemble

    sc = scene(cells=12)
    system = build_system(sc)
    f = np.repeat(np.array([[0.5], [0.2], [0.3]]), 12, axis=1)
    y = system.pack(f, np.zeros(12))
    sol = SimpleNamespace(t=np.array([0.0, 1.0]), y=np.stack([y, y], axis=1), nfev=0, njev=0, nlu=0)
    stats = assemble(sc, system, sol, 0.0, {"rhs": 0, "steps": 0}).stats
    assert stats["inventory_error"] == pytest.approx(0.2, abs=1e-12)
    assert stats["inventory_drift"] == 0.0
    # a run from the scene's own mixed start holds its fractions to round-off
    assert run(scene(cells=12, t_end=50)).stats["inventory_error"] < 1e-13


# --- the dilatancy solve: warm start and acceleration change the cost, not the fields -----------------
@pytest.mark.parametrize("theta", [25, 29])
def test_dilatancy_sweeps_reach_the_same_fixed_point_from_any_start(theta):
    import dataclasses

    sc = load_scene({"name": "t", "species": TERN2, "theta": theta, "depth": 20, "t_end": 10,
                     "model": {"parameter_set": "default", "numerics": {"cells": 48}}})
    system = build_system(sc)
    model = system.field_model
    f, v = state(system, lambda xi: np.stack([0.3 + 0.2 * (xi - 0.5), 0.3 + 0 * xi, 0.4 - 0.2 * (xi - 0.5)]))
    tight = dataclasses.replace(model, sweep_tolerance=1e-14, max_sweeps=200, acceleration=False).fields(f, v)
    # the fixed point: h holds the layer's solid volume, P its overburden, phi that of the face I
    K = system.h_min * sc.params["phi_max"]
    assert tight["h"] * (tight["phi_c"] @ system.grid.widths) == pytest.approx(K, rel=1e-13)
    phi_again = closures.phi_of_I(tight["I"], sc.params["phi_max"], sc.params["beta"], model.phi_min)
    np.testing.assert_allclose(tight["phi_f"][:-1], phi_again, rtol=0, atol=1e-12)
    far = np.full(system.grid.cells, 0.45)                                 # a poor start
    near = tight["phi_c"] * (1.0 + 1e-4 * np.sin(7.0 * system.grid.centres))   # a warm start
    for start in (None, far, near):
        for accelerate in (True, False):
            fl = dataclasses.replace(model, acceleration=accelerate).fields(f, v, start=start)
            # the sweeps stop when h moves by < sweep_tolerance of itself (1e-9 at rtol 1e-4):
            # the fixed point within a few times that
            assert model.sweep_tolerance == 1e-9
            assert abs(fl["h"] / tight["h"] - 1.0) < 10 * model.sweep_tolerance
            np.testing.assert_allclose(fl["phi_c"], tight["phi_c"], rtol=0, atol=10 * model.sweep_tolerance)


def test_dilatancy_sweep_tolerance_follows_the_integration_tolerance():
    from continuum.system import sweep_tolerance

    assert [sweep_tolerance(r) for r in (1e-1, 1e-4, 1e-7, 1e-12)] == [1e-7, 1e-9, 1e-12, 1e-13]
    sc = load_scene({"name": "t", "species": TERN2, "theta": 25, "depth": 20, "t_end": 10,
                     "model": {"parameter_set": "default", "numerics": {"cells": 16, "rtol": 1e-6, "atol": 1e-9}}})
    assert build_system(sc).field_model.sweep_tolerance == pytest.approx(1e-11)


@pytest.mark.parametrize("model", [{}, {"evolve": ["L", "S"]}, {"velocity": "steady"}, {"dilatancy": False},
                                   {"numerics": {"cells": 12, "face_order": 4}}])
def test_coloured_jacobian_is_the_column_by_column_difference_jacobian(model):
    """The banded Jacobian from one batched RHS equals the difference Jacobian formed one
    column at a time (with the same frozen h and P), and its pattern is every (row, column)
    of the same or a neighbouring cell (two on either side with the fourth-order exchanges),
    column by column, rows in order: nothing else is nonzero."""
    system = build_system(scene(cells=9, **model))
    f, v = state(system, lambda xi: np.stack([0.3 + 0.2 * (xi - 0.5), 0.3 + 0.1 * np.sin(6 * xi),
                                              0.4 - 0.2 * (xi - 0.5) - 0.1 * np.sin(6 * xi)]))
    y = system.pack(f, v)
    colouring = system.colouring
    nv, nc = system.n_vars, system.grid.cells
    halo = system.transport.halo
    assert colouring.colors == (2 * halo + 1) * nv
    expected = [(r, c) for c in range(nv * nc) for r in range(nv * nc) if abs(r // nv - c // nv) <= halo]
    assert list(zip(colouring.rows.tolist(), colouring.cols.tolist())) == expected
    J = system.jacobian(y).toarray()
    model_ = system.field_model
    frozen = model_.freeze(system.fields(*system.unpack(y)), 1) if model_.nonlocal_fields else None
    step = 1e-7 * np.maximum(1e-3, np.abs(y))
    base = system.rhs(y[None], frozen=frozen)[0]
    dense = np.empty_like(J)
    for j in range(y.size):
        yj = y.copy()
        yj[j] += step[j]
        dense[:, j] = (system.rhs(yj[None], frozen=frozen)[0] - base) / step[j]
    if system.all_evolved and system.n_species > 1:
        cells = dense.reshape(nc, nv, -1)
        cells[:, system.n_species - 1] = -cells[:, : system.n_species - 1].sum(axis=1)
    outside = np.ones_like(J, dtype=bool)
    outside[colouring.rows, colouring.cols] = False
    assert np.all(dense[outside] == 0.0) and np.all(J[outside] == 0.0)
    distance = np.abs(np.arange(y.size)[:, None] // nv - np.arange(y.size)[None, :] // nv)
    assert np.abs(dense[distance == halo]).max() > 1e-5 * np.abs(dense).max()      # the whole stencil is used
    np.testing.assert_allclose(J, dense, rtol=0, atol=1e-9 * np.abs(dense).max())


def test_the_band_lu_of_the_newton_matrix_equals_a_dense_solve():
    from continuum.newton import BandedIterationMatrix

    system = build_system(scene(cells=16))
    f, v = state(system, lambda xi: np.stack([0.3 + 0.2 * (xi - 0.5), 0.3 + 0 * xi, 0.4 - 0.2 * (xi - 0.5)]))
    J = system.jacobian(system.pack(f, v))
    matrix = BandedIterationMatrix(J)
    assert (matrix.band.kl, matrix.band.ku) == (2 * system.n_vars - 1, 2 * system.n_vars - 1)   # block-tridiagonal
    b = np.random.default_rng(3).normal(size=J.shape[0])
    for c in (0.01, 3.0):
        A = np.eye(J.shape[0]) - c * J.toarray()
        x = matrix.solve(matrix.factor(c * J), b)
        np.testing.assert_allclose(A @ x, b, rtol=0, atol=1e-10 * np.abs(b).max() * np.linalg.cond(A))
        # a matrix of another pattern (here: entries dropped) is scattered into the first one's band
        other = J.multiply(np.abs(J.toarray()) > 1e-3).tocsc()
        x = matrix.solve(matrix.factor(c * other), b)
        np.testing.assert_allclose((np.eye(J.shape[0]) - c * other.toarray()) @ x, b, rtol=0, atol=1e-8)


def test_the_default_integration_is_scipys_bdf_with_a_band_lu_and_conserves():
    """run() integrates with scipy's BDF (only its LU is the band one): scipy's own BDF on the same
    system takes the same steps and gives the same states."""
    from continuum.solver import SparseBDF

    sc = scene(cells=40, t_end=200)
    a, b = run(sc), run(sc, integrator=SparseBDF())
    for count in ("steps", "rhs_evaluations", "jacobian_evaluations", "lu_decompositions"):
        assert a.stats[count] == b.stats[count], count
    assert np.max(np.abs(a.y_com() - b.y_com())) < 1e-9
    system = build_system(sc)
    f0, _ = initial_fractions(sc.init, system.grid, system.diameters, sc.fractions, sc.species_names)
    plain = solve_ivp(lambda t, y: system.rhs(y), (0.0, 200.0), system.pack(f0, sc.start_shear * system.grid.centres),
                      method="BDF", t_eval=a.t, jac=lambda t, y: system.colouring.matrix(y),
                      rtol=sc.model["numerics"]["rtol"], atol=sc.model["numerics"]["atol"])
    f, _ = system.unpack(plain.y.T)
    # scipy's own call (the dilatancy sweeps not warm-started: the states move within their tolerance)
    assert np.max(np.abs(a.f - f)) < 1e-6
    assert a.stats["sum_f_error"] < 1e-13 and a.stats["inventory_drift"] < 1e-13
    assert min(a.stats["f_min"]) >= 0.0 and max(a.stats["f_max"]) <= 1.0
