"""The solver's BDF (:mod:`continuum.bdf`) against known solutions and against scipy's BDF, whose method it is."""

import numpy as np
import pytest
from scipy import sparse
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import bdf as scipy_bdf
from scipy.linalg import expm

from continuum import bdf


def diffusion(n=40, stiffness=400.0):
    """``y' = A y``, A the second-difference matrix (stiff, tridiagonal), and its Jacobian."""
    A = stiffness * sparse.diags([np.ones(n - 1), -2.0 * np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="csc")
    return (lambda t, y: A @ y), (lambda t, y: A), A


def robertson():
    """Robertson's chemical kinetics (stiff, nonlinear; y sums to 1 for all t) and its Jacobian."""
    def fun(t, y):
        return np.array([-0.04 * y[0] + 1e4 * y[1] * y[2],
                         0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2,
                         3e7 * y[1] ** 2])

    rows, cols = np.divmod(np.arange(9), 3)

    def jac(t, y):
        # every entry stored (zeros too): the band is that of the first Jacobian's pattern
        J = [-0.04, 1e4 * y[2], 1e4 * y[1], 0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1], 0.0, 6e7 * y[1], 0.0]
        return sparse.csc_matrix((J, (rows, cols)), shape=(3, 3))
    return fun, jac


def test_linear_stiff_system_matches_the_matrix_exponential():
    fun, jac, A = diffusion()
    y0 = np.sin(np.pi * np.linspace(0.02, 0.98, 40)) + 0.3
    times = np.linspace(0.0, 0.05, 11)
    sol = bdf.integrate(fun, jac, (0.0, 0.05), y0, times, rtol=1e-8, atol=1e-10)
    assert sol.status == 0 and np.array_equal(sol.t, times)
    exact = np.stack([expm(A.toarray() * t) @ y0 for t in times], axis=1)
    np.testing.assert_allclose(sol.y[:, 0], y0, rtol=0, atol=1e-15)      # t0 from the first step's interpolant
    assert np.max(np.abs(sol.y - exact)) < 1e-6 * np.max(np.abs(y0))


@pytest.mark.parametrize("problem", ["diffusion", "robertson"])
def test_steps_as_scipys_bdf(problem):
    """The same orders, steps, Newton iterations and Jacobian reuse as scipy's class: the same
    counts, and states that differ only by the LU's round-off."""
    if problem == "diffusion":
        fun, jac, _ = diffusion()
        y0, span, rtol, atol = np.linspace(1.0, 2.0, 40), (0.0, 0.2), 1e-6, 1e-9
    else:
        fun, jac = robertson()
        y0, span, rtol, atol = np.array([1.0, 0.0, 0.0]), (0.0, 1e5), 1e-6, 1e-10
    times = np.concatenate([[0.0], np.geomspace(1e-6, span[1], 40)])
    ours = bdf.integrate(fun, jac, span, y0, times, rtol, atol)
    ref = solve_ivp(fun, span, y0, method="BDF", jac=jac, t_eval=times, rtol=rtol, atol=atol)
    assert ours.status == ref.status == 0
    assert (ours.nfev, ours.njev, ours.nlu) == (ref.nfev, ref.njev, ref.nlu)
    np.testing.assert_array_equal(ours.t, ref.t)
    np.testing.assert_allclose(ours.y, ref.y, rtol=1e-9, atol=1e-12 * np.abs(ref.y).max())
    if problem == "robertson":
        np.testing.assert_allclose(ours.y.sum(axis=0), 1.0, rtol=0, atol=1e-12)   # a linear invariant BDF keeps


def test_newton_iterations_mean_what_scipys_constant_means(monkeypatch):
    fun, jac = robertson()
    times = np.geomspace(1e-6, 1e4, 30)
    ours = bdf.integrate(fun, jac, (0.0, 1e4), [1.0, 0.0, 0.0], times, 1e-6, 1e-10, newton_iterations=2)
    monkeypatch.setattr(scipy_bdf, "NEWTON_MAXITER", 2)
    ref = solve_ivp(fun, (0.0, 1e4), [1.0, 0.0, 0.0], method="BDF", jac=jac, t_eval=times, rtol=1e-6, atol=1e-10)
    assert (ours.nfev, ours.njev, ours.nlu) == (ref.nfev, ref.njev, ref.nlu)
    np.testing.assert_allclose(ours.y, ref.y, rtol=1e-9, atol=1e-15)
    default = bdf.integrate(fun, jac, (0.0, 1e4), [1.0, 0.0, 0.0], times, 1e-6, 1e-10)
    assert default.nfev != ours.nfev


def test_max_step_is_kept():
    fun, jac, _ = diffusion(n=10, stiffness=1.0)
    steps = []

    def counting(t, y):
        steps.append(t)
        return fun(t, y)
    sol = bdf.integrate(counting, jac, (0.0, 10.0), np.ones(10), [10.0], 1e-3, 1e-6, max_step=0.5)
    assert sol.status == 0 and sol.t.tolist() == [10.0]
    assert np.all(np.diff(np.unique(steps)) <= 0.5 + 1e-12)
    assert np.unique(steps).size >= 20


def test_a_blow_up_stops_with_scipys_message_at_the_time_reached():
    """``y' = y^2``, ``y(0) = 1``: ``y = 1/(1 - t)``, singular at t = 1."""
    def fun(t, y):
        return y * y

    def jac(t, y):
        return sparse.csc_matrix(np.diag(2.0 * y))
    times = np.linspace(0.0, 2.0, 201)
    sol = bdf.integrate(fun, jac, (0.0, 2.0), [1.0], times, 1e-6, 1e-9)
    ref = solve_ivp(fun, (0.0, 2.0), [1.0], method="BDF", jac=jac, t_eval=times, rtol=1e-6, atol=1e-9)
    assert sol.status == ref.status == -1 and sol.message == ref.message == bdf.TOO_SMALL_STEP
    assert sol.nfev == ref.nfev and sol.t[-1] == ref.t[-1] == 0.99       # the last output time before t = 1
    # the global error grows towards the singularity: ~1e-5 up to t = 0.5, ~1e-3 at y = 100
    np.testing.assert_allclose(sol.y[0], 1.0 / (1.0 - sol.t), rtol=2e-3)
    np.testing.assert_allclose(sol.y[0, :51], 1.0 / (1.0 - sol.t[:51]), rtol=3e-5)


@pytest.mark.parametrize("change, message", [
    ({"t_span": (1.0, 1.0)}, "must lie after the start"),
    ({"newton_iterations": 1}, "newton_iterations must be at least 2"),
    ({"t_eval": [0.0, 0.5, 0.4]}, "t_eval must increase strictly"),
    ({"t_eval": [0.0, 2.0]}, "lie within t_span"),
    ({"max_step": 0.0}, "max_step must be positive"),
])
def test_bad_arguments_are_refused(change, message):
    fun, jac, _ = diffusion(n=4)
    args = {"t_span": (0.0, 1.0), "t_eval": [0.0, 1.0], "newton_iterations": 4, "max_step": np.inf} | change
    with pytest.raises(ValueError, match=message):
        bdf.integrate(fun, jac, args["t_span"], np.ones(4), args["t_eval"], 1e-6, 1e-9, args["max_step"],
                      newton_iterations=args["newton_iterations"])


def test_a_jacobian_outside_the_first_band_is_refused():
    fun, _, A = diffusion(n=6)
    band = bdf.BandedIterationMatrix(A)
    wider = A + sparse.csc_matrix(([1.0], ([0], [3])), shape=A.shape)
    with pytest.raises(ValueError, match="left the band"):
        band.band_values(wider)


def test_the_model_does_not_import_scipy_integrate():
    """What a model job imports: scipy.integrate (and with it scipy.optimize and scipy.special,
    0.15-0.2 s of CPU per process) only for the reference strategies."""
    import subprocess
    import sys

    code = ("import sys, continuum, continuum.cli, analysis.figures, analysis.compare\n"
            "print(sorted({m.split('.')[1] for m in sys.modules if m.startswith('scipy.') and m.split('.')[1] in "
            "('integrate', 'optimize', 'special')}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
