"""The semi-discrete 1D system: species transport, momentum, dilatancy (MODEL.md).

Discretisation (finite volumes on ``xi = y/h``, see :mod:`continuum.grid`)
--------------------------------------------------------------------------
State per cell: the evolved species fractions ``f_i`` and, unless the velocity is
prescribed, the streamwise velocity ``v``; variables are interleaved cell by cell so that
the Jacobian is block-tridiagonal (banded).

Species (``df_i/dt = -(1/h) d/dxi (J_i^seg + J_i^diff)``, zero flux at base and surface).
With ``sum_j f_j = 1`` the flux of species i is a sum of pair exchanges,

    J_i = sum_j q_ij,   q_ij = u_ij f_i f_j - D (f_j df_i/dy - f_i df_j/dy),

``u_ij = A_i alpha_ij`` the pair's relative segregation velocity. Each face uses the
Scharfetter-Gummel (exponentially fitted) form of the exchange,

    q_ij = (D/dy) [B(-Pe) f_i,k f_j,k+1 - B(Pe) f_i,k+1 f_j,k],   Pe = u_ij dy / D,
    B(x) = x/(exp(x) - 1),

which is second order where the cell Peclet number is small, reduces to upwinding where it
is large (the top cells, where u/D ~ 1/P), takes from a cell only what the cell holds
(so f_i >= 0), and is antisymmetric in (i, j): ``sum_i J_i = 0`` exactly, so ``sum_i f_i``
and every inventory are kept to round-off.

Momentum (``phi dv/dt = phi sin(theta) + (1/h) dtau/dxi``): ``tau = mu(I) P gd/|gd|_eps`` at
faces, ``v = 0`` at the base, ``tau = 0`` at the surface. ``|gd|_eps = sqrt(gd^2 + eps^2)``
regularises the yield jump at rest (eps from the scene, default 1e-5).

Dilatancy: ``phi = max(phi_min, phi_max - beta I)`` at faces from the face inertial number,
cells take the mean of their faces, ``P = G h int_xi^1 phi`` and
``h = h_min phi_max / int_0^1 phi``; this algebraic coupling is solved by a few fixed-point
sweeps (contraction ~ beta I / phi, a few per cent; 4 sweeps leave ~3e-7 d in y_com). At the
surface face (P = 0) the inertial number is that of the face below: the continuum I stays
finite at a free surface, and ``I = inf`` there (``phi_min`` in the top half cell) was a
first-order error in h that dominated the y_com error (0.012 d at 80 cells on tern-1.5).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Mapping

import numpy as np
from scipy import sparse

from . import closures
from .grid import Grid


def sg_exchange(pe, d_over_dy, up, down):
    """Scharfetter-Gummel pair exchange ``(D/dy) [B(-Pe) up - B(Pe) down]``, ``B(x) = x/(exp(x) - 1)``.

    ``up = f_a,k f_b,k+1`` moves species a up, ``down = f_a,k+1 f_b,k`` moves it down. With
    ``Bs = B(|Pe|)`` (the small weight) and ``B(-|Pe|) = Bs + |Pe|`` the bracket is
    ``Bs (up - down) + Pe * (up if Pe > 0 else down)``: both weights stay non-negative and
    exact for any Pe (no cancellation, no overflow), so an empty cell gives nothing away.
    """
    ax = np.maximum(np.abs(pe), 1e-300)          # B(1e-300) = 1 to round-off; Pe = 0 for equal sizes
    bs = ax / np.expm1(np.minimum(ax, 700.0))    # B(|Pe|), 0 to round-off beyond |Pe| = 700
    return d_over_dy * (bs * (up - down) + pe * np.where(pe > 0.0, up, down))


@dataclasses.dataclass(frozen=True)
class Pairs:
    """Ordered species pairs (a, b) whose exchange ``q_ab`` is assembled.

    ``alpha_ab = sign (phi C - 1) L (1 + kappa X)`` with ``X = F_a`` when a is the larger
    and ``X = 1 - F_b`` when a is the smaller; see :mod:`continuum.closures`.
    """

    a: np.ndarray
    b: np.ndarray
    c_shape: np.ndarray      # (1 - l1 e^{-r/R1})(1 + l2 e^{-r/R2}) with r = d_large/d_small
    lift: np.ndarray         # lift factor (1 where lift is off)
    sign: np.ndarray         # 1 (a larger), -r^2 (1 + r) (a smaller), 0 (equal sizes)
    kappa: np.ndarray        # k_ab
    a_larger: np.ndarray     # bool
    antisymmetric: bool      # True: also J_b -= q_ab


def make_pairs(diameters, params, theta, lift, evolved: np.ndarray | None) -> Pairs:
    """Pairs for all-N antisymmetric assembly (``evolved`` None) or each evolved species' own row."""
    d = np.asarray(diameters, dtype=float)
    n = d.size
    if evolved is None:
        order = np.argsort(-d, kind="stable")
        rank = np.empty(n, int)
        rank[order] = np.arange(n)
        pairs = [(i, j) for i in range(n) for j in range(n) if rank[i] < rank[j]]
    else:
        pairs = [(i, j) for i in evolved for j in range(n) if j != i]
    a = np.array([p[0] for p in pairs], dtype=int)
    b = np.array([p[1] for p in pairs], dtype=int)
    big = np.maximum(d[a], d[b])
    small = np.minimum(d[a], d[b])
    r = big / small
    equal = np.abs(r - 1.0) <= 1e-12
    c_shape = (1.0 - params["lambda1"] * np.exp(-r / params["R1"])) * (1.0 + params["lambda2"] * np.exp(-r / params["R2"]))
    lift_f = closures.lift_factor(r, theta, lift["A"], lift["B"]) if lift else np.ones_like(r)
    a_larger = d[a] > d[b] * (1 + 1e-12)
    sign = np.where(equal, 0.0, np.where(a_larger, 1.0, -(r**2) * (1.0 + r)))
    kappa = np.where(equal, 0.0, np.where(a_larger, r, -r / (1.0 + r)))
    return Pairs(a, b, c_shape, lift_f, sign, kappa, a_larger, evolved is None)


@dataclasses.dataclass(frozen=True)
class System:
    """Everything the right-hand side needs; built once per run by :func:`build_system`."""

    grid: Grid
    diameters: np.ndarray
    theta: float
    params: Mapping[str, float]
    G: float                      # g cos(theta)(1 - a tan(theta))
    h_min: float
    dilatancy: bool
    phi_fixed: float
    phi_min: float
    solve_momentum: bool
    eps: float
    pairs: Pairs
    groups: np.ndarray
    evolved: np.ndarray           # indices of the species in the state
    left_out: int | None          # species reconstructed as 1 - sum (N-1 mode)
    fixed_point_sweeps: int = 4
    chi_phi: float = 0.0          # model.phi_composition: phi_max(f) (closures.phi_max_of_composition); 0: one phi_max

    @property
    def n_species(self) -> int:
        return self.diameters.size

    @property
    def n_vars(self) -> int:
        return self.evolved.size + (1 if self.solve_momentum else 0)

    @property
    def size(self) -> int:
        return self.n_vars * self.grid.cells

    # -- state layout -------------------------------------------------------------
    def pack(self, f: np.ndarray, v: np.ndarray | None) -> np.ndarray:
        """(N, nc) fractions and (nc,) velocity -> interleaved state vector."""
        parts = [f[self.evolved]]
        if self.solve_momentum:
            parts.append(v[None, :])
        return np.concatenate(parts, axis=0).T.reshape(-1).copy()

    def unpack(self, y: np.ndarray):
        """State (..., n) -> full fractions (..., N, nc) and velocity (..., nc) or None."""
        nc = self.grid.cells
        Y = np.swapaxes(y.reshape(y.shape[:-1] + (nc, self.n_vars)), -1, -2)
        ne = self.evolved.size
        if self.left_out is None:
            f = Y[..., :ne, :]
        else:
            f = np.empty(y.shape[:-1] + (self.n_species, nc))
            f[..., self.evolved, :] = Y[..., :ne, :]
            f[..., self.left_out, :] = 1.0 - Y[..., :ne, :].sum(axis=-2)
        v = Y[..., ne, :] if self.solve_momentum else None
        return f, v

    # -- constant arrays (built once per system) --------------------------------------------
    @functools.cached_property
    def _const(self) -> dict:
        """Grid factors, pressure at fixed phi and the pair coefficients, computed once."""
        g, p, pr = self.grid, self.params, self.pairs
        nc = g.cells
        w = g.widths
        tail = np.cumsum(w[::-1])[::-1]                     # int_xi^1 dxi at faces 0..nc-1
        d_a = self.diameters[pr.a]
        x_larger = pr.a_larger
        const = {
            "w_rev": np.ascontiguousarray(w[::-1]),
            "inv_w": 1.0 / w,
            "inv_spacing": 1.0 / g.spacing,                 # faces 0..nc-1 (face 0: base to centre 0)
            "spacing_in": g.spacing[1:],                    # interior faces 1..nc-1
            # pairs: alpha = sign lift (phi C - 1)(1 + kappa X), X = F[x_index] or 1 - F[x_index]
            "x_index": np.where(x_larger, pr.a, pr.b),
            "k0": (1.0 + np.where(x_larger, 0.0, pr.kappa))[:, None],
            "k1": np.where(x_larger, pr.kappa, -pr.kappa)[:, None],
            "c_shape": pr.c_shape[:, None],
            # Pe = u dy / D with u = cos(theta) d_a^2 |gd| alpha / (6 c mu P): |gd| cancels
            "pe_coef": (pr.sign * pr.lift * math.cos(self.theta) * d_a**2 / (6.0 * self.params["c"]))[:, None],
            "groups_trivial": bool(np.array_equal(self.groups, np.eye(self.n_species))),
            "all_evolved": self.left_out is None and np.array_equal(self.evolved, np.arange(self.n_species)),
        }
        if not (self.solve_momentum and self.dilatancy):
            # phi and h fixed in time: the pressure never changes
            if self.solve_momentum:
                phi_val = self.phi_fixed
            else:
                I_ss = closures.steady_inertial_number(self.theta, p)
                const["I_ss"] = I_ss
                phi_val = float(closures.phi_of_I(I_ss, p["phi_max"], p["beta"], self.phi_min)) if self.dilatancy else self.phi_fixed
            h = self.h_min * p["phi_max"] / phi_val
            P_f = np.zeros(nc + 1)
            P_f[:-1] = self.G * h * phi_val * tail
            const.update(phi_val=phi_val, h=h, P_f=P_f, sqrt_P=np.sqrt(P_f[:-1]))
        return const

    # -- algebraic fields -----------------------------------------------------------
    def fields(self, f, v, frozen=None):
        """Solids fraction, pressure, layer height and face shear rates for a state.

        Returns a dict with ``phi_c`` (cells), ``phi_f``, ``P_f``, ``gd`` (all nc+1 faces,
        base first, surface last), ``h``, ``dmix_c``, ``dmix_f`` (faces; ends copy the end
        cells), and ``rate``, ``I`` (regularised shear rate and inertial number on faces
        0..nc-1; the surface face, P = 0, is left out). ``frozen`` (``h``, ``P_f`` of another
        state) skips the nonlocal coupling, as used for the banded Jacobian.

        At the surface face, where ``P = 0``, the inertial number is taken from the face below
        (``phi_f`` at the surface = ``phi_f`` one face down): the continuum ``I`` stays finite
        at a free surface (uniform ``I_ss`` in steady flow), and ``I = inf`` there would make
        the top half cell ``phi_min`` and put a first-order error in ``h``.
        """
        c = self._const
        p = self.params
        nc = self.grid.cells
        batch = f.shape[:-2]
        dmix_c = np.matmul(self.diameters, f)
        dmix_f = np.empty(batch + (nc + 1,))
        np.add(dmix_c[..., 1:], dmix_c[..., :-1], out=dmix_f[..., 1:-1])
        dmix_f[..., 1:-1] *= 0.5
        dmix_f[..., 0] = dmix_c[..., 0]
        dmix_f[..., -1] = dmix_c[..., -1]
        dmix_lo = dmix_f[..., :-1]
        eps2 = self.eps * self.eps
        gd = np.empty(batch + (nc + 1,))

        if not self.solve_momentum:
            # prescribed quasi-steady mu(I) velocity: I = I_ss everywhere, no momentum solve
            P_f = c["P_f"] if frozen is None else frozen["P_f"]
            h = np.full(batch, c["h"])
            phi_c = np.full(batch + (nc,), c["phi_val"])
            phi_f = np.full(batch + (nc + 1,), c["phi_val"])
            gd[...] = c["I_ss"] * np.sqrt(P_f) / dmix_f
            rate = np.sqrt(gd[..., :-1] ** 2 + eps2)
            I = rate * dmix_lo / np.sqrt(P_f[..., :-1])
            return {"phi_c": phi_c, "phi_f": phi_f, "P_f": P_f, "gd": gd, "h": h, "dmix_c": dmix_c,
                    "dmix_f": dmix_f, "rate": rate, "I": I}

        # velocity differences over the centre spacing at faces 0..nc-1 (v = 0 at the base)
        dvs = np.empty(batch + (nc,))
        dvs[..., 0] = v[..., 0]
        np.subtract(v[..., 1:], v[..., :-1], out=dvs[..., 1:])
        dvs *= c["inv_spacing"]

        if frozen is None and not self.dilatancy:
            h = np.full(batch, c["h"])
            P_f = np.broadcast_to(c["P_f"], batch + (nc + 1,))
            np.multiply(dvs, 1.0 / c["h"], out=gd[..., :-1])
            gd[..., -1] = gd[..., -2]
            rate = np.sqrt(gd[..., :-1] ** 2 + eps2)
            I = rate * dmix_lo / c["sqrt_P"]
            phi_c = np.full(batch + (nc,), self.phi_fixed)
            phi_f = np.full(batch + (nc + 1,), self.phi_fixed)
            return {"phi_c": phi_c, "phi_f": phi_f, "P_f": P_f, "gd": gd, "h": h, "dmix_c": dmix_c,
                    "dmix_f": dmix_f, "rate": rate, "I": I}

        if self.chi_phi:
            # beyond the paper: phi_max of the local composition at faces 0..nc-1 (face values of f
            # as for d_mix: mean of the neighbouring cells, the base face takes the first cell)
            f_lo = np.empty(f.shape)
            f_lo[..., 0] = f[..., 0]
            np.add(f[..., 1:], f[..., :-1], out=f_lo[..., 1:])
            f_lo[..., 1:] *= 0.5
            phimax_lo = closures.phi_max_of_composition(np.moveaxis(f_lo, -2, 0), self.diameters, p["phi_max"],
                                                        self.chi_phi)
        else:
            phimax_lo = p["phi_max"]

        def phi_from(h, P_lo):
            """Face shear rates, inertial numbers and phi for a height and pressure (faces 0..nc-1)."""
            np.divide(dvs, h[..., None], out=gd[..., :-1])
            rate = np.sqrt(gd[..., :-1] ** 2 + eps2)
            I = rate * dmix_lo / np.sqrt(P_lo)
            if not self.dilatancy:
                return rate, I, np.full(batch + (nc + 1,), self.phi_fixed), np.full(batch + (nc,), self.phi_fixed)
            phi_f = np.empty(batch + (nc + 1,))
            np.maximum(self.phi_min, phimax_lo - p["beta"] * I, out=phi_f[..., :-1])
            phi_f[..., -1] = phi_f[..., -2]
            phi_c = phi_f[..., 1:] + phi_f[..., :-1]
            phi_c *= 0.5
            return rate, I, phi_f, phi_c

        if frozen is not None:
            h, P_f = frozen["h"], frozen["P_f"]
            rate, I, phi_f, phi_c = phi_from(h, P_f[..., :-1])
        else:
            K = self.h_min * p["phi_max"]
            phi_c = np.full(batch + (nc,), p["phi_max"])
            P_f = np.zeros(batch + (nc + 1,))
            for _ in range(self.fixed_point_sweeps):
                S = np.cumsum(phi_c[..., ::-1] * c["w_rev"], axis=-1)[..., ::-1]   # int_xi^1 phi dxi
                h = K / S[..., 0]
                np.multiply((self.G * h)[..., None], S, out=P_f[..., :-1])
                rate, I, phi_f, phi_c = phi_from(h, P_f[..., :-1])
            h = K / (phi_c @ self.grid.widths)
        gd[..., -1] = gd[..., -2]
        return {"phi_c": phi_c, "phi_f": phi_f, "P_f": P_f, "gd": gd, "h": h, "dmix_c": dmix_c, "dmix_f": dmix_f,
                "rate": rate, "I": I}

    # -- right-hand side --------------------------------------------------------------
    def rhs(self, y: np.ndarray, frozen=None, return_fields: bool = False):
        """Time derivative of the state (any leading batch shape)."""
        c = self._const
        p = self.params
        pr = self.pairs
        nc = self.grid.cells
        f, v = self.unpack(y)
        fl = self.fields(f, v, frozen)
        h, P_f, gd, rate, I = fl["h"], fl["P_f"], fl["gd"], fl["rate"], fl["I"]
        P = P_f[..., :-1]
        hh = h[..., None]
        mu = closures.mu_of_I(I, p["mu_s"], p["mu_m"], p["I0"])        # faces 0..nc-1

        # --- species: pair exchanges at the interior faces 1..nc-1
        bd2 = fl["dmix_f"][..., 1:-1] ** 2
        bd2 *= p["b"]
        dy = hh * c["spacing_in"]
        d_over_dy = rate[..., 1:] * bd2 / dy                               # D/dy
        pe_face = dy / (mu[..., 1:] * P[..., 1:] * bd2)                    # Pe / (pe_coef alpha')
        f_face = f[..., 1:] + f[..., :-1]
        f_face *= 0.5
        F = f_face if c["groups_trivial"] else np.matmul(self.groups, f_face)
        phi_in = fl["phi_f"][..., None, 1:-1]
        pe = (phi_in * c["c_shape"] - 1.0) * (c["k0"] + c["k1"] * F[..., c["x_index"], :])
        pe *= c["pe_coef"]
        pe *= pe_face[..., None, :]
        fa, fb = f[..., pr.a, :], f[..., pr.b, :]
        q = sg_exchange(pe, d_over_dy[..., None, :], fa[..., :-1] * fb[..., 1:], fa[..., 1:] * fb[..., :-1])
        J = np.zeros(f.shape[:-1] + (nc + 1,))
        np.matmul(self._scatter, q, out=J[..., 1:-1])
        dfdt = J[..., :-1] - J[..., 1:]
        dfdt *= (c["inv_w"] / hh)[..., None, :]

        out = np.empty(y.shape[:-1] + (nc, self.n_vars))
        ne = self.evolved.size
        out[..., :ne] = np.swapaxes(dfdt if c["all_evolved"] else dfdt[..., self.evolved, :], -1, -2)
        if self.solve_momentum:
            tau = mu * P * gd[..., :-1] / rate                             # tau = 0 at the surface face
            dtau = np.empty(tau.shape)
            np.subtract(tau[..., 1:], tau[..., :-1], out=dtau[..., :-1])
            np.negative(tau[..., -1], out=dtau[..., -1])
            dtau *= c["inv_w"]
            dtau /= hh * fl["phi_c"]
            dtau += math.sin(self.theta)
            out[..., ne] = dtau
        out = out.reshape(y.shape)
        return (out, fl) if return_fields else out

    # -- banded Jacobian -----------------------------------------------------------------
    def _jacobian_values(self, y: np.ndarray) -> np.ndarray:
        """Entries of the Jacobian on :attr:`_pattern`, from one batched RHS evaluation.

        Columns are coloured by (cell mod 3, variable), so ``3 n_vars`` perturbed states
        give every entry; the unperturbed state rides in the same batch. Pressure and layer
        height are frozen at ``y``'s values: the weak nonlocal coupling through dilatancy is
        left out, which changes Newton's convergence rate, not the solution.

        The difference step is ``1e-7 max(|y|, 1e-3)``: small next to the yield kink of
        ``tau`` (``gd ~ eps``, i.e. velocity differences ``eps h dxi``, ~1e-7 on a thin layer
        or a fine grid). A step of 1e-7 spanned the kink, Newton failed on the start from
        rest, and a 5 d layer at 144 cells took 18000 RHS evaluations instead of 1000.
        """
        f, v = self.unpack(y)
        fl = self.fields(f, v)
        rows, cols, color, ncolor = self._pattern
        step = 1e-7 * np.maximum(1e-3, np.abs(y))
        Y = np.repeat(y[None, :], ncolor + 1, axis=0)
        Y[self._column_color, np.arange(self.size)] += step
        F = self.rhs(Y, frozen={"h": np.full(ncolor + 1, float(fl["h"])), "P_f": np.repeat(fl["P_f"][None], ncolor + 1, 0)})
        return (F[color, rows] - F[ncolor, rows]) / step[cols]

    def jacobian(self, y: np.ndarray) -> sparse.csc_matrix:
        """Block-tridiagonal finite-difference Jacobian as a sparse matrix (see :meth:`_jacobian_values`)."""
        rows, cols, _, _ = self._pattern
        n = self.size
        return sparse.csc_matrix((self._jacobian_values(y), (rows, cols)), shape=(n, n))

    @functools.cached_property
    def _column_color(self) -> np.ndarray:
        cols = np.arange(self.size)
        return (cols // self.n_vars % 3) * self.n_vars + cols % self.n_vars

    @functools.cached_property
    def _pattern(self):
        nv, nc = self.n_vars, self.grid.cells
        rows, cols = [], []
        for j in range(nv * nc):
            cell = j // nv
            lo, hi = max(cell - 1, 0), min(cell + 1, nc - 1)
            r = np.arange(lo * nv, (hi + 1) * nv)
            rows.append(r)
            cols.append(np.full(r.size, j))
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        return rows, cols, self._column_color[cols], 3 * nv

    @functools.cached_property
    def _scatter(self) -> np.ndarray:
        """(N, P) matrix adding each pair exchange to species a (and subtracting from b)."""
        pr = self.pairs
        S = np.zeros((self.n_species, pr.a.size))
        S[pr.a, np.arange(pr.a.size)] = 1.0
        if pr.antisymmetric:
            S[pr.b, np.arange(pr.a.size)] = -1.0
        return S


def build_system(scene, grid: Grid | None = None, h_min: float | None = None) -> System:
    """Turn a resolved :class:`scene.Scene` into a :class:`System`."""
    from .grid import stretched_grid

    model = scene.model
    num = model["numerics"]
    grid = grid or stretched_grid(num["cells"], num["surface_refinement"])
    d = np.asarray(scene.diameters, dtype=float)
    params = dict(scene.params)
    lift = model["lift"] if model["lift"]["enabled"] else None
    names = scene.species_names
    if model["evolve"] is None:
        evolved = np.arange(d.size)
        left_out = None
        pair_rows = None
    else:
        evolved = np.array([names.index(n) for n in model["evolve"]], dtype=int)
        left_out = int(next(i for i in range(d.size) if i not in evolved))
        pair_rows = evolved
    groups = closures.size_groups(d) if model["same_size_is_one_material"] else np.eye(d.size)
    phi_fixed = model["phi_fixed"] if model["phi_fixed"] is not None else params["phi_max"]
    return System(
        grid=grid,
        diameters=d,
        theta=scene.theta,
        params=params,
        G=closures.pressure_factor(scene.theta, params["a"]),
        h_min=float(h_min if h_min is not None else scene.depth),
        dilatancy=bool(model["dilatancy"]),
        phi_fixed=float(phi_fixed),
        phi_min=float(model["phi_min"]),
        solve_momentum=model["velocity"] == "solve",
        eps=float(model["shear_rate_regularisation"]),
        pairs=make_pairs(d, params, scene.theta, lift, pair_rows),
        groups=groups,
        evolved=evolved,
        left_out=left_out,
        chi_phi=float(params["chi_phi"]) if model["phi_composition"] else 0.0,
    )
