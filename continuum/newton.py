"""BDF's Newton matrix with the dilatancy's depth and pressure coupling (``dilatancy_jacobian: exact``).

scipy's BDF (:class:`scipy.integrate.BDF`, through :func:`scipy.integrate.solve_ivp`) integrates
every scene; with the scenes' default Jacobian (h and P of the state frozen, a banded csc matrix)
it factorises ``I - c J`` by its own sparse LU. Where a scene asks for the exact dilatancy Jacobian
(``model.numerics.dilatancy_jacobian: exact``: tern-1.5-30, a fast flow whose whole layer crosses
phi's floor), :class:`BorderedBDF` is scipy's BDF with only its linear algebra replaced: the Jacobian
is a :class:`BorderedLinearisation` (banded, with the depth as one border unknown,
:meth:`continuum.system.ColouredJacobian.bordered`) and ``I - c J`` is solved through one band LU
and the border's Schur complement (:class:`BorderedIterationMatrix`). Steps, orders, error control
and Newton iterations are scipy's.

Why it stays (the project keeps a speed trick only where it saves 10 % of what a user waits for):
tern-1.5-30 with the frozen Jacobian takes 7025 RHS evaluations and 8.3-9.2 s of CPU (its Newton
iterations fail for ~250 time units where the layer crosses phi_min; 1.2-119 s at neighbouring
numerics), with this one 1441 RHS and 1.3-1.4 s, the same error against a 1152-cell reference
(3.65e-4 against 3.74e-4 d_s): about 7 s of CPU of the ~60 core-seconds of ``snakemake continuum``
(2026-12-23, machine shared with other jobs; the measurement in the module's commit).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import sparse
from scipy.integrate import BDF
from scipy.linalg import lapack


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

    #: numpy leaves ``c * J`` to :meth:`__rmul__` (scipy's BDF forms ``I - c * J``)
    __array_ufunc__ = None

    @property
    def shape(self) -> tuple[int, int]:
        return (self.state_index.size,) * 2

    def __rmul__(self, c):
        return NewtonMatrix(float(c), self)


@dataclasses.dataclass(frozen=True)
class NewtonMatrix:
    """``I - c J`` of a :class:`BorderedLinearisation`, not formed: what :class:`BorderedIterationMatrix` factorises."""

    c: float
    linearisation: BorderedLinearisation


class Identity:
    """scipy's BDF's ``self.I``: ``Identity() - c * J`` is the :class:`NewtonMatrix` ``(c, J)``."""

    def __sub__(self, scaled: NewtonMatrix) -> NewtonMatrix:
        return scaled


class BorderedIterationMatrix:
    """``I - c J`` of a :class:`BorderedLinearisation`: one band LU (LAPACK ``dgbtrf``) of ``A0 - c A1``
    and the border by its Schur complement (two band solves per factorisation, one per solve)."""

    def __init__(self, lin: BorderedLinearisation):
        pattern = lin.pattern
        m = pattern.shape[0]
        cols = np.repeat(np.arange(m), np.diff(pattern.indptr))
        rows = pattern.indices
        self.m, self.state_index = m, lin.state_index
        self.kl = int(max(0, np.max(rows - cols, initial=0)))
        self.ku = int(max(0, np.max(cols - rows, initial=0)))
        self.ldab = 2 * self.kl + self.ku + 1
        # flat index of entry (row, col) in the transposed (m, ldab) C-order band array
        self.position = cols * self.ldab + (self.kl + self.ku + rows - cols)
        self.nnz = pattern.nnz

    def _band_solve(self, factors, b):
        lu, piv = factors
        return lapack.dgbtrs(lu, self.kl, self.ku, b, piv)[0]

    def factor(self, newton: NewtonMatrix):
        c, lin = newton.c, newton.linearisation
        if lin.pattern.nnz != self.nnz or not np.array_equal(lin.state_index, self.state_index):
            raise ValueError("the bordered linearisation changed its pattern")
        band_t = np.zeros((self.m, self.ldab))
        band_t.reshape(-1)[self.position] = lin.a0 - c * lin.a1
        lu, piv, info = lapack.dgbtrf(band_t.T, self.kl, self.ku, overwrite_ab=True)
        if info < 0:
            raise ValueError(f"dgbtrf: illegal argument {-info}")
        # info > 0: an exact zero pivot; the solve gives inf/nan, which scipy's Newton iteration
        # treats as a failure (a smaller step), as it does a singular SuperLU factor
        factors = (lu, piv)
        border_column = self._band_solve(factors, lin.u0 - c * lin.u1)
        schur = 1.0 - lin.border_value * border_column[lin.border_index]
        return factors, border_column, lin.border_value, lin.border_index, schur

    def solve(self, factored, b):
        factors, border_column, value, index, schur = factored
        r = np.zeros(self.m)
        r[self.state_index] = b
        z = self._band_solve(factors, r)
        s = -value * z[index] / schur
        z -= border_column * s
        return z[self.state_index]


class BorderedBDF(BDF):
    """scipy's BDF whose Jacobian ``jac(t, y)`` is a :class:`BorderedLinearisation`: its Newton
    matrices are factorised by :class:`BorderedIterationMatrix`; everything else is scipy's.

    ``solve_ivp(fun, t_span, y0, method=BorderedBDF, jac=jac, ...)``; ``jac`` must be callable.
    """

    def __init__(self, fun, t0, y0, t_bound, jac=None, **options):
        if not callable(jac):
            raise ValueError("BorderedBDF needs jac(t, y) -> BorderedLinearisation")
        super().__init__(fun, t0, y0, t_bound, jac=jac, **options)
        self.iteration_matrix = BorderedIterationMatrix(self.J)

        def lu(newton):
            self.nlu += 1
            return self.iteration_matrix.factor(newton)

        self.lu, self.solve_lu, self.I = lu, self.iteration_matrix.solve, Identity()

    def _validate_jac(self, jac, sparsity):
        def jac_wrapped(t, y):
            self.njev += 1
            return jac(t, y)

        J = jac_wrapped(self.t, self.y)
        if not isinstance(J, BorderedLinearisation) or J.shape != (self.n, self.n):
            raise ValueError(f"jac must give a BorderedLinearisation of shape {(self.n, self.n)}")
        return jac_wrapped, J
