"""The fourth-order face exchanges (``model.numerics.face_order: 4``): reconstruction, order,
conservation, positivity and what it buys on a layered start (its five-cell Jacobian:
tests/test_continuum_system.py)."""

import numpy as np
import pytest

from continuum import run
from continuum.grid import Grid, face_reconstruction, stretched_grid
from continuum.system import blend_fourth_order, build_system, sg_bracket
from scene import load_scene

TERN2 = [{"name": n, "d": d, "fraction": 1 / 3} for n, d in (("L", 2.0), ("M", 1.5), ("S", 1.0))]


def scene(cells=24, t_end=10, init="mixed", **numerics):
    return load_scene({"name": "t", "species": TERN2, "theta": 25, "depth": 20, "t_end": t_end, "init": init,
                       "model": {"parameter_set": "default",
                                 "numerics": {"cells": cells, "face_order": 4, **numerics}}})


def cell_averages(antiderivative, faces):
    return np.diff(antiderivative(faces)) / np.diff(faces)


def test_uniform_grid_weights_are_the_classical_fourth_order_stencils():
    dx = 0.1
    values, gradients = face_reconstruction(Grid(faces=np.linspace(0.0, 1.0, 11)))
    assert values.shape == gradients.shape == (7, 4)
    np.testing.assert_allclose(values, np.tile([-1 / 12, 7 / 12, 7 / 12, -1 / 12], (7, 1)), rtol=0, atol=1e-13)
    np.testing.assert_allclose(gradients * dx, np.tile([1 / 12, -15 / 12, 15 / 12, -1 / 12], (7, 1)), rtol=0,
                               atol=1e-12)


def test_reconstruction_is_exact_for_cubics_on_a_stretched_grid():
    grid = stretched_grid(30, 4.0)
    values, gradients = face_reconstruction(grid)
    cubic = np.polynomial.Polynomial([0.3, -1.2, 2.5, 4.0])
    f = cell_averages(cubic.integ(), grid.faces)
    faces = grid.faces[2:-2]
    windows = np.lib.stride_tricks.sliding_window_view(f, 4)
    np.testing.assert_allclose((windows * values).sum(axis=1), cubic(faces), rtol=0, atol=1e-12)
    np.testing.assert_allclose((windows * gradients).sum(axis=1), cubic.deriv()(faces), rtol=0, atol=1e-10)


def test_reconstruction_refuses_a_grid_too_small_for_its_stencil():
    with pytest.raises(ValueError, match="at least 4 cells"):
        face_reconstruction(Grid(faces=np.linspace(0.0, 1.0, 4)))


def exchange_error(cells, order, u_over_d=2.0):
    """Largest error of a binary pair's exchange at the inner faces (over D), smooth profile, constant u/D."""
    grid = Grid(faces=np.linspace(0.0, 1.0, cells + 1))
    exact_a = lambda x: 0.5 + 0.2 * np.sin(2 * np.pi * x)                          # noqa: E731
    antiderivative = lambda x: 0.5 * x - 0.2 * np.cos(2 * np.pi * x) / (2 * np.pi)   # noqa: E731
    fa = cell_averages(antiderivative, grid.faces)
    f = np.stack([fa, 1.0 - fa])
    system = build_system(scene(cells=cells, surface_refinement=1))
    pairs = system.transport.pairs
    a, b = int(pairs.a[0]), int(pairs.b[0])
    fp = np.zeros((3, cells))
    fp[a], fp[b] = f[0], f[1]
    dx = 1.0 / cells
    pe = np.full((pairs.a.size, cells - 1), u_over_d * dx)
    fA, fB = fp[pairs.a], fp[pairs.b]
    up, down = fA[:, :-1] * fB[:, 1:], fA[:, 1:] * fB[:, :-1]
    bracket = sg_bracket(pe, up, down)
    if order == 4:
        blend_fourth_order(bracket, fp, pe, up * down, pairs, system.transport.reconstruction, fade=0.0)
    x = grid.faces[2:-2]
    va, dva = exact_a(x), 0.4 * np.pi * np.cos(2 * np.pi * x)
    # q/(D/dy) = Pe f_a f_b - dy (f_b f_a' - f_a f_b'), f_b = 1 - f_a
    exact = u_over_d * dx * va * (1 - va) - dx * dva              # (1 - f_a) f_a' + f_a f_a' = f_a'
    return np.max(np.abs(bracket[0, 1:-1] - exact)) / dx        # the flux's error over D


@pytest.mark.parametrize("order, expected", [(2, 2.0), (4, 4.0)])
def test_pair_exchange_converges_at_its_order(order, expected):
    errors = [exchange_error(n, order) for n in (40, 80, 160)]
    observed = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(observed - expected) < 0.3), observed


def test_the_fade_keeps_the_correction_off_an_empty_cell():
    """Where species a is absent from cell k, neither face of k moves any a out of it: f_a stays >= 0."""
    system = build_system(scene(cells=24))
    rng = np.random.default_rng(7)
    f = rng.uniform(0.05, 1.0, size=(3, 24))
    f[0, 9:12] = 0.0                                        # an empty stretch of L, with a sharp edge
    f /= f.sum(axis=0)
    v = 2.0 * (1.0 - (1.0 - system.grid.centres) ** 1.5)
    fields = system.fields(f, v)
    rates = system.transport.rates(f, fields)
    assert np.all(rates[0, 9:12] >= 0.0)
    # without the fade, the fourth-order correction takes from an empty cell next to the edge
    tr = system.transport
    fa, fb = f[tr.pairs.a], f[tr.pairs.b]
    up, down = fa[:, :-1] * fb[:, 1:], fa[:, 1:] * fb[:, :-1]
    pe = np.full(up.shape, 0.05)
    unfaded = blend_fourth_order(sg_bracket(pe, up, down), f, pe, up * down, tr.pairs, tr.reconstruction, fade=0.0)
    faded = blend_fourth_order(sg_bracket(pe, up, down), f, pe, up * down, tr.pairs, tr.reconstruction)
    def outflow(q):
        """L leaving cells 9..11: its exchange at their top faces less that at their bottom faces."""
        exchange = (tr.scatter @ q)[0]                      # interior faces 1..nc-1
        return exchange[9:12] - exchange[8:11]

    assert np.any(outflow(unfaded) > 1e-6)
    assert np.all(outflow(faded) <= 1e-15)


def test_conservation_and_bounds_from_a_layered_start():
    r = run(scene(cells=48, t_end=600, init="lnb"))
    assert r.stats["sum_f_error"] < 1e-13 and r.stats["inventory_drift"] < 1e-13
    assert r.f.min() > -1e-12 and r.f.max() < 1 + 1e-12


def test_layered_start_is_closer_to_a_fine_run_than_second_order():
    """The large-near-base start of tern-2-lnb (t = 300, 16 d_s deep): fourth-order exchanges at 48
    cells against second order at 48, both against a 192-cell fourth-order run."""
    def ycom(cells, order, **numerics):
        sc = load_scene({"name": "t", "species": TERN2, "theta": 25, "depth": 16, "t_end": 300, "init": "lnb",
                         "model": {"parameter_set": "default",
                                   "numerics": {"cells": cells, "surface_refinement": 1, "face_order": order,
                                                **numerics}}})
        return run(sc).y_com()

    reference = ycom(192, 4, rtol=1e-7, atol=1e-10)
    second, fourth = (np.abs(ycom(48, order, rtol=1e-6, atol=1e-9) - reference).max() for order in (2, 4))
    assert fourth < second / 3, (second, fourth)
