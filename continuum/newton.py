"""scipy's BDF with a band LU of its Newton matrix, and the exact dilatancy Jacobian's bordered form.

Every scene is integrated by scipy's BDF (:class:`scipy.integrate.BDF` through
:func:`scipy.integrate.solve_ivp`: its orders, step-size and error control, Newton iteration and
Jacobian reuse). :class:`BandedBDF` replaces only its linear algebra: the Newton matrix ``I - c J``
of the solver's banded Jacobian is factorised by LAPACK's band LU (``dgbtrf``/``dgbtrs``,
:class:`BandedIterationMatrix`) instead of SuperLU; where a scene asks for the exact dilatancy
Jacobian (``model.numerics.dilatancy_jacobian: exact``: tern-1.5-30, a fast flow whose whole layer
crosses phi's floor) the Jacobian is a :class:`BorderedLinearisation` (banded, with the depth as one
border unknown, :meth:`continuum.system.ColouredJacobian.bordered`), solved through one band LU and
the border's Schur complement (:class:`BorderedIterationMatrix`).

Why they stay (the project keeps a speed trick only where it saves 10 % of what a user waits
for; 2026-12-23, CPU time, the machine shared with other jobs, alternating runs): the band LU
makes a tern-1.5 solve 0.30 s instead of 0.38 s with SuperLU (the same steps), the 43 other model
cases 14.1 s instead of 16.9 s; the exact Jacobian makes tern-1.5-30 1441 RHS evaluations and
1.3-1.6 s instead of 7025 and 8.3-10.4 s with the frozen one (its Newton iterations fail for ~250
time units where the layer crosses phi_min; 1.2-119 s at neighbouring numerics), at the same error
against a 1152-cell reference (3.65e-4 against 3.74e-4 d_s). ``continuum.solver.SparseBDF`` is
scipy's BDF untouched (SuperLU, frozen Jacobian).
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
    """scipy's BDF's ``self.I`` in :class:`BandedBDF`: ``Identity() - c * J`` is ``c * J`` itself (a sparse
    matrix, or a :class:`NewtonMatrix`), which the iteration matrix turns into the factors of ``I - c J``."""

    def __sub__(self, scaled):
        return scaled


class BandLU:
    """LAPACK band LU of matrices on one fixed sparse pattern (csc): the pattern's band and the
    place of each of its entries in the band storage, computed once."""

    def __init__(self, pattern):
        m = pattern.shape[0]
        self.cols = np.repeat(np.arange(m), np.diff(pattern.indptr))
        self.rows = pattern.indices.copy()
        self.indptr = pattern.indptr.copy()
        self.m = m
        self.kl = int(max(0, np.max(self.rows - self.cols, initial=0)))
        self.ku = int(max(0, np.max(self.cols - self.rows, initial=0)))
        self.ldab = 2 * self.kl + self.ku + 1
        self.position = self.place(self.rows, self.cols)
        self.diagonal = np.arange(m) * self.ldab + self.kl + self.ku

    def place(self, rows, cols):
        """Flat index of entries (row, col) in the transposed (m, ldab) C-order band array."""
        return cols * self.ldab + (self.kl + self.ku + rows - cols)

    def band_array(self, values, identity: bool = False) -> np.ndarray:
        band_t = np.zeros((self.m, self.ldab))
        band_t.reshape(-1)[self.position] = values
        if identity:
            band_t.reshape(-1)[self.diagonal] += 1.0
        return band_t

    def factor(self, band_t):
        lu, piv, info = lapack.dgbtrf(band_t.T, self.kl, self.ku, overwrite_ab=True)
        if info < 0:
            raise ValueError(f"dgbtrf: illegal argument {-info}")
        # info > 0: an exact zero pivot; the solve gives inf/nan, which scipy's Newton iteration
        # treats as a failure (a smaller step), as it does a singular SuperLU factor
        return lu, piv

    def solve(self, factors, b):
        lu, piv = factors
        return lapack.dgbtrs(lu, self.kl, self.ku, b, piv)[0]


class BandedIterationMatrix:
    """``I - c J`` of a banded csc Jacobian by :class:`BandLU` (what scipy's BDF hands over is ``c J``)."""

    def __init__(self, J):
        self.band = BandLU(sparse.csc_matrix(J))

    def values(self, cJ) -> np.ndarray:
        """Entries of ``c J`` on the first Jacobian's pattern (another pattern is scattered into it)."""
        band = self.band
        cJ = sparse.csc_matrix(cJ)
        if np.array_equal(cJ.indptr, band.indptr) and np.array_equal(cJ.indices, band.rows):
            return cJ.data
        coo = cJ.tocoo()
        if np.any(coo.row - coo.col > band.kl) or np.any(coo.col - coo.row > band.ku):
            raise ValueError("the Jacobian left the band of the first one")
        flat = np.zeros(band.m * band.ldab)
        np.add.at(flat, band.place(coo.row, coo.col), coo.data)
        return flat[band.position]

    def factor(self, cJ):
        return self.band.factor(self.band.band_array(-self.values(cJ), identity=True))

    def solve(self, factors, b):
        return self.band.solve(factors, b)


class BorderedIterationMatrix:
    """``I - c J`` of a :class:`BorderedLinearisation`: one band LU (LAPACK ``dgbtrf``) of ``A0 - c A1``
    and the border by its Schur complement (two band solves per factorisation, one per solve)."""

    def __init__(self, lin: BorderedLinearisation):
        self.band = BandLU(lin.pattern)
        self.m, self.state_index, self.nnz = lin.pattern.shape[0], lin.state_index, lin.pattern.nnz

    def factor(self, newton: NewtonMatrix):
        c, lin = newton.c, newton.linearisation
        if lin.pattern.nnz != self.nnz or not np.array_equal(lin.state_index, self.state_index):
            raise ValueError("the bordered linearisation changed its pattern")
        factors = self.band.factor(self.band.band_array(lin.a0 - c * lin.a1))
        border_column = self.band.solve(factors, lin.u0 - c * lin.u1)
        schur = 1.0 - lin.border_value * border_column[lin.border_index]
        return factors, border_column, lin.border_value, lin.border_index, schur

    def solve(self, factored, b):
        factors, border_column, value, index, schur = factored
        r = np.zeros(self.m)
        r[self.state_index] = b
        z = self.band.solve(factors, r)
        s = -value * z[index] / schur
        z -= border_column * s
        return z[self.state_index]


class BandedBDF(BDF):
    """scipy's BDF whose Newton matrices ``I - c J`` are factorised by a band LU: ``jac(t, y)`` gives
    a banded sparse matrix (:class:`BandedIterationMatrix`) or a :class:`BorderedLinearisation`
    (:class:`BorderedIterationMatrix`); everything else is scipy's.

    ``solve_ivp(fun, t_span, y0, method=BandedBDF, jac=jac, ...)``; ``jac`` must be callable.
    """

    def __init__(self, fun, t0, y0, t_bound, jac=None, **options):
        if not callable(jac):
            raise ValueError("BandedBDF needs jac(t, y): a banded sparse matrix or a BorderedLinearisation")
        super().__init__(fun, t0, y0, t_bound, jac=jac, **options)
        bordered = isinstance(self.J, BorderedLinearisation)
        self.iteration_matrix = (BorderedIterationMatrix if bordered else BandedIterationMatrix)(self.J)

        def lu(newton_matrix):
            self.nlu += 1
            return self.iteration_matrix.factor(newton_matrix)

        # scipy forms ``self.I - c * J``: with Identity that hands over ``c * J`` unformed
        self.lu, self.solve_lu, self.I = lu, self.iteration_matrix.solve, Identity()

    def _validate_jac(self, jac, sparsity):
        def jac_wrapped(t, y):
            self.njev += 1
            J = jac(t, y)
            return J if isinstance(J, BorderedLinearisation) else sparse.csc_matrix(J)

        J = jac_wrapped(self.t, self.y)
        if J.shape != (self.n, self.n):
            raise ValueError(f"jac gives shape {J.shape}, expected {(self.n, self.n)}")
        return jac_wrapped, J
