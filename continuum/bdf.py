"""Variable-order BDF integration with a band Newton matrix: the solver's default time stepper.

The method is scipy's :class:`scipy.integrate.BDF` (Shampine & Reichelt's quasi-constant step
NDF of orders 1-5 in the difference form of [1]; the same orders, step-size and order control,
error estimate, Newton iteration and Jacobian reuse, step for step), written out for this
solver's system: the Newton matrix ``I - c J`` of its banded Jacobian is factorised by LAPACK's
band LU (:class:`BandedIterationMatrix`), and output times are filled from each step's
interpolant, as :func:`scipy.integrate.solve_ivp` does. Why not scipy's class itself: the
wrappers around it (``solve_ivp``'s and ``OdeSolver``'s, the sparse matrices passed through its
Jacobian wrapper) cost 4 % of a 136-cell tern-1.5 run (``benchmarks/continuum_speed.py
--same-numerics``), and ``import scipy.integrate`` (which pulls in ``scipy.optimize`` and
``scipy.special``) 0.15 s of CPU of every model job's start. ``tests/test_continuum_bdf.py``
holds it to scipy's class (the same counts and states) and to problems with known solutions.

[1] L. F. Shampine, M. W. Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18 (1997).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import sparse
from scipy.linalg import lapack

MAX_ORDER = 5
#: scipy's default: Newton iterations per step before the step is cut (also in the step-size safety factor)
NEWTON_ITERATIONS = 4
MIN_FACTOR, MAX_FACTOR = 0.2, 10.0
EPS = np.finfo(float).eps
#: NDF's kappa per order (Shampine & Reichelt; 0 at order 5: plain BDF)
KAPPA = np.array([0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0])
GAMMA = np.hstack((0.0, np.cumsum(1.0 / np.arange(1, MAX_ORDER + 1))))
ALPHA = (1.0 - KAPPA) * GAMMA
ERROR_CONST = KAPPA * GAMMA + 1.0 / np.arange(1, MAX_ORDER + 2)
TOO_SMALL_STEP = "Required step size is less than spacing between numbers."


class BandedIterationMatrix:
    """``I - c J`` of a Jacobian with a fixed banded pattern, factorised by LAPACK ``gbtrf``.

    :meth:`newton_matrix` scatters the entries of ``c J`` (on the pattern of the first
    Jacobian) into LAPACK's band storage through an index computed once, so one
    factorisation costs ``O(n kl (kl + ku))`` and one solve ``O(n (kl + ku))`` instead of
    SuperLU's general sparse LU (with its ordering and fill-in: 4 ms and 0.6 ms on the 896
    unknowns of a ternary at 224 cells, against ~0.1 ms and ~0.03 ms here).

    Parameters
    ----------
    J : scipy.sparse matrix (n, n)
        A Jacobian of the pattern later ones share (csc).
    """

    def __init__(self, J):
        J = sparse.csc_matrix(J)
        n = J.shape[0]
        cols = np.repeat(np.arange(n), np.diff(J.indptr))
        rows = J.indices
        self.n = n
        self.kl = int(max(0, np.max(rows - cols, initial=0)))
        self.ku = int(max(0, np.max(cols - rows, initial=0)))
        self.ldab = 2 * self.kl + self.ku + 1
        self.indices = J.indices.copy()
        self.indptr = J.indptr.copy()
        self.position = self._positions(rows, cols)
        self.diagonal = np.arange(n) * self.ldab + self.kl + self.ku

    def _positions(self, rows, cols):
        """Flat index of entry (row, col) in the transposed (n, ldab) C-order band array."""
        return cols * self.ldab + (self.kl + self.ku + rows - cols)

    def band_values(self, J) -> np.ndarray:
        """A Jacobian's entries on the pattern (a sparse matrix of another pattern is rearranged)."""
        if not (sparse.issparse(J) and J.format == "csc"):
            J = sparse.csc_matrix(J)
        if J.nnz == self.position.size and np.array_equal(J.indices, self.indices) \
                and np.array_equal(J.indptr, self.indptr):
            return J.data
        coo = J.tocoo()
        if np.any(coo.row - coo.col > self.kl) or np.any(coo.col - coo.row > self.ku):
            raise ValueError("the Jacobian left the band of the first one")
        flat = np.zeros(self.n * self.ldab)
        np.add.at(flat, self._positions(coo.row, coo.col), coo.data)
        return flat[self.position]

    def band_array(self, values: np.ndarray) -> np.ndarray:
        """Band storage (the array that :meth:`factor` takes) of the matrix with ``values`` on the pattern."""
        band_t = np.zeros((self.n, self.ldab))
        band_t.reshape(-1)[self.position] = values
        return band_t

    def newton_matrix(self, c: float, values: np.ndarray) -> np.ndarray:
        """Band storage of ``I - c J``; ``values``: J on the pattern."""
        band_t = self.band_array(-c * values)
        band_t.reshape(-1)[self.diagonal] += 1.0
        return band_t

    def factor(self, band_t):
        """LU factors ``(lu, piv)`` of a band array from :meth:`newton_matrix` (LAPACK ``dgbtrf``)."""
        lu, piv, info = lapack.dgbtrf(band_t.T, self.kl, self.ku, overwrite_ab=True)
        if info < 0:
            raise ValueError(f"dgbtrf: illegal argument {-info}")
        # info > 0: an exact zero pivot; the solve gives inf/nan, which the Newton iteration
        # treats as a failure (a smaller step), as scipy's BDF does SuperLU's singular factor
        return lu, piv

    def solve(self, factors, b):
        lu, piv = factors
        x, info = lapack.dgbtrs(lu, self.kl, self.ku, b, piv)
        return x

    def factor_newton(self, c: float, values):
        """Factors of ``I - c J`` (``values``: J on the pattern, from :meth:`band_values`)."""
        return self.factor(self.newton_matrix(c, values))


@dataclasses.dataclass(frozen=True)
class BorderedLinearisation:
    """A Jacobian given through auxiliary unknowns and one border unknown (a dense coupling kept banded).

    On ``z``, the state interleaved with auxiliary unknowns (``state_index``: the state's places
    in ``z``), and one more unknown ``s``, the linear system

        (A0 - c A1) z + (u0 - c u1) s = r,      border_value z[border_index] + s = 0

    with ``r`` the state's right-hand side on its places and zero elsewhere, gives the state's
    part of ``z`` as ``(I - c J)^-1`` of that right-hand side: ``A0`` holds the identity on
    the state's rows and the auxiliary unknowns' own (c-free) equations, ``A1`` and ``u1`` the
    state rows' Jacobian with respect to the state, the auxiliary unknowns and ``s``. Used
    for the dilatancy's pressure and depth (:meth:`continuum.system.ColouredJacobian.bordered`).

    ``pattern`` is a csc matrix of the (fixed) band pattern; ``a0``, ``a1`` the two matrices'
    entries on it, in its order.
    """

    pattern: sparse.csc_matrix
    a0: np.ndarray
    a1: np.ndarray
    u0: np.ndarray
    u1: np.ndarray
    border_index: int
    border_value: float
    state_index: np.ndarray


class BorderedIterationMatrix:
    """``I - c J`` of a :class:`BorderedLinearisation`: one band LU of ``A0 - c A1`` and the border
    by its Schur complement (two band solves per factorisation, one per solve)."""

    def __init__(self, lin: BorderedLinearisation):
        self.band = BandedIterationMatrix(lin.pattern)
        self.m = lin.pattern.shape[0]
        self.state_index = lin.state_index

    def band_values(self, lin: BorderedLinearisation) -> BorderedLinearisation:
        if lin.pattern.nnz != self.band.position.size or not np.array_equal(lin.state_index, self.state_index):
            raise ValueError("the bordered linearisation changed its pattern")
        return lin

    def factor_newton(self, c: float, lin: BorderedLinearisation):
        band = self.band
        factors = band.factor(band.band_array(lin.a0 - c * lin.a1))
        border_column = band.solve(factors, lin.u0 - c * lin.u1)
        schur = 1.0 - lin.border_value * border_column[lin.border_index]
        return factors, border_column, lin.border_value, lin.border_index, schur

    def solve(self, factors, b):
        band_factors, border_column, value, index, schur = factors
        r = np.zeros(self.m)
        r[self.state_index] = b
        z = self.band.solve(band_factors, r)
        s = -value * z[index] / schur
        z -= border_column * s
        return z[self.state_index]


@dataclasses.dataclass
class Integration:
    """What :func:`integrate` returns: the fields of scipy's ``OdeResult`` that the solver reads.

    ``t`` the output times reached, ``y`` the states there ``(n, T)``, ``status`` 0 (reached
    the end) or -1 (failed; ``message`` says why), and the counts of RHS and Jacobian
    evaluations and LU factorisations.
    """

    t: np.ndarray
    y: np.ndarray
    status: int
    message: str
    nfev: int
    njev: int
    nlu: int


def rms_norm(x: np.ndarray) -> float:
    """Root-mean-square norm (scipy's ``_ivp.common.norm``)."""
    return float(np.linalg.norm(x)) / x.size ** 0.5


def difference_rescaling(order: int, factor: float) -> np.ndarray:
    """The matrix that rescales the difference array to a step ``factor`` times as long."""
    i = np.arange(1, order + 1)[:, None]
    j = np.arange(1, order + 1)
    M = np.zeros((order + 1, order + 1))
    M[1:, 1:] = (i - 1 - factor * j) / i
    M[0] = 1
    return np.cumprod(M, axis=0)


#: ``difference_rescaling(order, 1)`` per order (the same every step)
UNIT_RESCALING = tuple(difference_rescaling(order, 1.0) for order in range(MAX_ORDER + 1))


def change_step(D: np.ndarray, order: int, factor: float) -> None:
    """Rescale the difference array ``D`` in place for a step ``factor`` times as long."""
    RU = difference_rescaling(order, factor).dot(UNIT_RESCALING[order])
    D[:order + 1] = np.dot(RU.T, D[:order + 1])


def initial_step(fun, t0, y0, f0, t_bound, max_step, rtol, atol) -> float:
    """Hairer, Norsett & Wanner's first step for an error of order 2 (scipy's ``select_initial_step``)."""
    interval_length = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0, d1 = rms_norm(y0 / scale), rms_norm(f0 / scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, interval_length)
    f1 = fun(t0 + h0, y0 + h0 * f0)
    d2 = rms_norm((f1 - f0) / scale) / h0
    h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** 0.5
    return min(100 * h0, h1, interval_length, max_step)


def newton_solve(fun, t_new, y_predict, c, psi, factors, band, scale, tol, iterations,
                 persist_below_tolerance: bool = False):
    """The step's implicit equations by Newton's method with the frozen factors (scipy's ``solve_bdf_system``).

    ``persist_below_tolerance``: a correction that did not shrink but is already below ``tol``
    does not end the iteration (scipy's rule ends it at any ratio >= 1); see :func:`integrate`.
    Returns ``(converged, iterations taken, y, d)``, ``d`` the sum of the corrections.
    """
    d = 0
    y = y_predict.copy()
    dy_norm_old = None
    converged = False
    for k in range(iterations):
        f = fun(t_new, y)
        if not np.all(np.isfinite(f)):
            break
        dy = band.solve(factors, c * f - psi - d)
        dy_norm = rms_norm(dy / scale)
        rate = None if dy_norm_old is None else dy_norm / dy_norm_old
        if rate is not None and (rate >= 1 or rate ** (iterations - k) / (1 - rate) * dy_norm > tol) \
                and not (persist_below_tolerance and dy_norm <= tol):
            break
        y += dy
        d += dy
        if dy_norm == 0 or rate is not None and rate < 1 and rate / (1 - rate) * dy_norm < tol:
            converged = True
            break
        dy_norm_old = dy_norm
    return converged, k + 1, y, d


def interpolate(t_out, t, h, order, D) -> np.ndarray:
    """The step's interpolating polynomial (backward differences ``D`` at ``t``, step ``h``) at ``t_out``, ``(n, m)``."""
    t_shift = t - h * np.arange(order)
    denom = h * (1 + np.arange(order))
    p = np.cumprod((t_out - t_shift[:, None]) / denom[:, None], axis=0)
    return np.dot(D[1:order + 1].T, p) + D[0][:, None]


def integrate(fun, jac, t_span, y0, t_eval, rtol: float, atol, max_step: float = np.inf,
              newton_iterations: int = NEWTON_ITERATIONS, persist_below_tolerance: bool = False) -> Integration:
    """Integrate ``dy/dt = fun(t, y)`` from ``t_span[0]`` to ``t_span[1]``, states at ``t_eval``.

    Parameters
    ----------
    fun : callable ``(t, y) -> (n,)``
    jac : callable ``(t, y) -> scipy.sparse matrix`` or :class:`BorderedLinearisation`
        Jacobian of ``fun``; every one on the band (or bordered pattern) of the first (taken at ``t0``).
    t_span : (float, float)
        Start and end, end after start.
    y0 : array (n,)
    t_eval : array
        Increasing output times in ``t_span``; the states there come from the interpolant of
        the step that covers each (``t0`` from the first step's).
    rtol, atol : float (atol also per component)
        Local error tolerances (``atol + rtol |y|``), as scipy's.
    max_step : float
        Longest step.
    newton_iterations : int
        Newton iterations per step before the step is cut (scipy: 4), at least 2: convergence
        is judged by the ratio of two successive corrections.
    persist_below_tolerance : bool
        False (scipy's rule): an iteration whose correction did not shrink is abandoned (the
        Jacobian is refreshed, then the step cut). True: not while the correction is already
        below Newton's tolerance. For an exact Jacobian of a right-hand side with kinks
        (phi's floor ``phi_min``, crossed by a whole layer at once on tern-1.5-30): there a
        second correction a little larger than a first one of about the tolerance is the
        kink's, not a stale Jacobian's, and the third contracts (tern-1.5-30 at 352 cells,
        surface refinement 4: 1025 RHS evaluations and 51 Jacobians instead of 5664 and 418; its
        default, 288 cells at face order 4: 911 and 45 instead of 1413 and 77).
    """
    t0, t_bound = float(t_span[0]), float(t_span[1])
    if not t_bound > t0:
        raise ValueError(f"the end time {t_bound} must lie after the start {t0}")
    if int(newton_iterations) < 2:
        raise ValueError(f"newton_iterations must be at least 2, got {newton_iterations}")
    iterations = int(newton_iterations)
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or np.any(np.diff(t_eval) <= 0) or np.any((t_eval < t0) | (t_eval > t_bound)):
        raise ValueError("t_eval must increase strictly and lie within t_span")
    if not max_step > 0:
        raise ValueError(f"max_step must be positive, got {max_step}")
    newton_tol = max(10 * EPS / rtol, min(0.03, rtol ** 0.5))
    rtol = max(rtol, 100 * EPS)
    atol = np.asarray(atol, dtype=float)
    y = np.array(y0, dtype=float)
    n = y.size
    counts = {"fev": 0, "jev": 0, "lu": 0}

    def rhs(t, state):
        counts["fev"] += 1
        return np.asarray(fun(t, state), dtype=float)

    def jacobian(t, state):
        counts["jev"] += 1
        return jac(t, state)

    f = rhs(t0, y)
    h_abs = initial_step(rhs, t0, y, f, t_bound, max_step, rtol, atol)
    J0 = jacobian(t0, y)
    shape = (J0.state_index.size,) * 2 if isinstance(J0, BorderedLinearisation) else J0.shape
    if shape != (n, n):
        raise ValueError(f"the Jacobian has shape {shape}, expected {(n, n)}")
    band = BorderedIterationMatrix(J0) if isinstance(J0, BorderedLinearisation) else BandedIterationMatrix(J0)
    J = band.band_values(J0)

    def factor(c, values):
        counts["lu"] += 1
        return band.factor_newton(c, values)

    D = np.empty((MAX_ORDER + 3, n))
    D[0] = y
    D[1] = f * h_abs
    order, n_equal_steps, factors = 1, 0, None
    t = t0
    out_y = np.empty((n, t_eval.size))
    next_out = 0
    status, message = None, ""

    while status is None:
        # -- one step (scipy's BDF._step_impl) ----------------------------------------------
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            change_step(D, order, max_step / h_abs)
            h_abs, n_equal_steps = max_step, 0
        elif h_abs < min_step:
            change_step(D, order, min_step / h_abs)
            h_abs, n_equal_steps = min_step, 0
        current_jac = False
        step_accepted = False
        while not step_accepted:
            if h_abs < min_step:
                status, message = -1, TOO_SMALL_STEP
                break
            t_new = t + h_abs
            if t_new - t_bound > 0:
                t_new = t_bound
                change_step(D, order, abs(t_new - t) / h_abs)
                n_equal_steps = 0
                factors = None
            h = t_new - t
            h_abs = abs(h)
            y_predict = np.sum(D[:order + 1], axis=0)
            scale = atol + rtol * np.abs(y_predict)
            psi = np.dot(D[1:order + 1].T, GAMMA[1:order + 1]) / ALPHA[order]
            converged = False
            c = h / ALPHA[order]
            while not converged:
                if factors is None:
                    factors = factor(c, J)
                converged, n_iter, y_new, d = newton_solve(rhs, t_new, y_predict, c, psi, factors, band, scale,
                                                           newton_tol, iterations, persist_below_tolerance)
                if not converged:
                    if current_jac:
                        break
                    J = band.band_values(jacobian(t_new, y_predict))
                    factors = None
                    current_jac = True
            if not converged:
                h_abs *= 0.5
                change_step(D, order, 0.5)
                n_equal_steps = 0
                factors = None
                continue
            safety = 0.9 * (2 * iterations + 1) / (2 * iterations + n_iter)
            scale = atol + rtol * np.abs(y_new)
            error_norm = rms_norm(ERROR_CONST[order] * d / scale)
            if error_norm > 1:
                factor_h = max(MIN_FACTOR, safety * error_norm ** (-1 / (order + 1)))
                h_abs *= factor_h
                change_step(D, order, factor_h)
                n_equal_steps = 0
                # Newton converged: the factors stay (only the step changed)
            else:
                step_accepted = True
        if status is not None:
            break
        n_equal_steps += 1
        t = t_new
        # the differences of the new interpolating polynomial (d = D^{k+1} y_n)
        D[order + 2] = d - D[order + 1]
        D[order + 1] = d
        for i in reversed(range(order + 1)):
            D[i] += D[i + 1]
        if n_equal_steps >= order + 1:
            error_m_norm = rms_norm(ERROR_CONST[order - 1] * D[order] / scale) if order > 1 else np.inf
            error_p_norm = rms_norm(ERROR_CONST[order + 1] * D[order + 2] / scale) if order < MAX_ORDER else np.inf
            error_norms = np.array([error_m_norm, error_norm, error_p_norm])
            with np.errstate(divide="ignore"):
                factors_h = error_norms ** (-1 / np.arange(order, order + 3))
            order += int(np.argmax(factors_h)) - 1
            factor_h = min(MAX_FACTOR, safety * np.max(factors_h))
            h_abs *= factor_h
            change_step(D, order, factor_h)
            n_equal_steps = 0
            factors = None
        if t - t_bound >= 0:
            status = 0
        # -- output times in (t_old, t] (t0 itself in the first step) from the step's interpolant
        last = int(np.searchsorted(t_eval, t, side="right"))
        if last > next_out:
            out_y[:, next_out:last] = interpolate(t_eval[next_out:last], t, h_abs, order, D)
            next_out = last

    return Integration(t=t_eval[:next_out].copy(), y=out_y[:, :next_out], status=status, message=message or "The solver successfully reached the end.",
                       nfev=counts["fev"], njev=counts["jev"], nlu=counts["lu"])
