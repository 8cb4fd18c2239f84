"""The semi-discrete 1D system: species transport, momentum, dilatancy (docs/model.md).

Discretisation (finite volumes on ``xi = y/h``, see :mod:`continuum.grid`)
--------------------------------------------------------------------------
State per cell: the evolved species fractions ``f_i`` and, unless the velocity is
prescribed, the streamwise velocity ``v``; variables are interleaved cell by cell so that
the Jacobian is block-tridiagonal (banded).

Every physical quantity comes from :mod:`continuum.closures` (segregation pairs and their
force, prefactor, diffusivity, mixture diameter, inertial number, mu(I), phi(I), pressure,
shear stress); this module only places them on faces and cells. It is split by concern:

- a **field model** (:class:`PrescribedVelocity`, :class:`FixedPhi`, :class:`Dilatant`,
  :class:`GivenFlow`), chosen once by :func:`build_system`, turns a state (and, for the given
  flow, the time) into the algebraic fields (phi, P, h, shear rates, I, mu) on faces and cells;
- :class:`SpeciesTransport`: the face fluxes of the species and their rates of change;
- :func:`momentum_rate`: the velocity's rate of change;
- :class:`ColouredJacobian`: the banded finite-difference Jacobian (columns coloured by cell mod 3,
  or mod 5 for the fourth-order exchanges), with h and P frozen; or, with
  ``model.numerics.dilatancy_jacobian: exact``, its bordered form that adds their coupling
  (:meth:`ColouredJacobian.bordered`).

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
and every inventory are kept to round-off. At uniform f it is the closure flux
``closures.segregation_flux`` exactly (``B(-x) - B(x) = x``); at vanishing Pe it tends to
that flux plus ``-D df_i/dy``. With ``model.numerics.face_order: 4`` the exchanges of faces
2..nc-2 are blended towards the central exchange of fourth-order face values and gradients
(:func:`blend_fourth_order`): fourth order in the bulk, SG at large Pe and next to (nearly)
empty cells, so positivity and conservation stay; one cell's rate then depends on two cells on
either side (a five-cell Jacobian stencil). It pays where the transport at a sharp interface
dominates the error (the layered starts: about 8x less y_com error at 288 cells); elsewhere the
second-order fields (phi, P, the velocity) keep the scheme second order overall.

Momentum (``phi dv/dt = phi sin(theta) + (1/h) dtau/dxi``): ``tau = mu(I) P gd/|gd|_eps`` at
faces, ``v = 0`` at the base, ``tau = 0`` at the surface. ``|gd|_eps = sqrt(gd^2 + eps^2)``
regularises the yield jump at rest (eps from the scene, default 1e-5).

Dilatancy: ``phi = max(phi_min, phi_max - beta I)`` at faces from the face inertial number,
cells take the mean of their faces, ``P = G h int_xi^1 phi`` and
``h = h_min phi_max / int_0^1 phi``; this algebraic coupling is solved by fixed-point sweeps
until no face's phi moves by more than ``1e-5 rtol`` (times phi_max; :func:`sweep_tolerance`:
1e-9 at the default rtol; a test on h alone passed falsely after an extrapolated sweep, and a
fixed count of three sweeps left 2e-5 d in y_com at 25 deg but 7e-3 d at 30 deg). The sweeps start
from phi of the previous state the integrator evaluated (``start``; else from phi of the
steady inertial number) and are Anderson(1)-accelerated: the dominant mode of the map, a
uniform change of phi, has the multiplier ``-beta I/phi`` (plain sweeps oscillate, slowly in
fast flows). On tern-1.5 this takes 1.7 sweeps per evaluation instead of 3.8, on tern-1.5-30
2.2 instead of 6.1. At the
surface face (P = 0) the inertial number is that of the face below: the continuum I stays
finite at a free surface, and ``I = inf`` there (``phi_min`` in the top half cell) was a
first-order error in h that dominated the y_com error (0.012 d at 80 cells on tern-1.5).
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import math
from typing import Mapping

import numpy as np
from scipy import sparse

from scene.given_flow import GivenFlowTable, read_given_flow, run_start
from scene.solids import solid_depth_at_rest

from . import closures
from .grid import Grid, face_reconstruction, stretched_grid
from .newton import BorderedLinearisation


#: ``r = F_a,k F_b,k+1 F_a,k+1 F_b,k`` of a face at which the fourth-order correction has half
#: its weight (both species of the pair at about 1 % in the face's cells)
FOURTH_ORDER_FADE = 1e-4


def sg_bracket(pe, up, down):
    """Scharfetter-Gummel pair exchange over ``D/dy``: ``B(-Pe) up - B(Pe) down``, ``B(x) = x/(exp(x) - 1)``.

    ``up = f_a,k f_b,k+1`` moves species a up, ``down = f_a,k+1 f_b,k`` moves it down. With
    ``Bs = B(|Pe|)`` (the small weight) and ``B(-|Pe|) = Bs + |Pe|`` the bracket is
    ``Bs (up - down) + Pe * (up if Pe > 0 else down)``: both weights stay non-negative and
    exact for any Pe (no cancellation, no overflow), so an empty cell gives nothing away.
    """
    ax = np.maximum(np.abs(pe), 1e-300)          # B(1e-300) = 1 to round-off; Pe = 0 for equal sizes
    bs = ax / np.expm1(np.minimum(ax, 700.0))    # B(|Pe|), 0 to round-off beyond |Pe| = 700
    return bs * (up - down) + pe * np.where(pe > 0.0, up, down)


def blend_fourth_order(bracket, f, pe, occupancy, pairs, weights, fade: float = FOURTH_ORDER_FADE):
    """Move the SG brackets of faces 2..nc-2 towards the fourth-order central pair exchange, in place.

    The central bracket ``Pe f_a f_b - dy (f_b df_a/dy - f_a df_b/dy)`` takes the face values and
    gradients of the cubic through four cell averages (``weights``, ``(4, 2, 1, nc-3)``: for each
    cell of the stencil the weights of the value and of the gradient times the centre spacing,
    :func:`continuum.grid.face_reconstruction`). Its weight
    ``w = r/(r + fade) / (1 + (Pe/2)^4)``, ``r`` = ``occupancy`` ``= F_a,k F_b,k+1 F_a,k+1 F_b,k``
    at the interior faces (F the size-group concentrations, ``f`` itself unless species share a
    size), is 1 to ``O(Pe^4)`` in the bulk, where the cell Peclet number is small, so the scheme is
    fourth order there; it falls to SG (upwinding) where Pe is large (the top cells) and where a
    cell of the face holds (almost) none of either material, so that no correction takes from an
    empty cell: ``F_a,k = 0`` makes ``w = 0`` at both faces of cell k, and every material's f stays
    non-negative as with SG alone. Species of one size share their weights, so they stay one
    material (two halves of a species move as the whole; a tag without its material's company in a
    cell is not kept >= 0 by the weight). A sum of pair exchanges, it keeps ``sum_i J_i = 0`` and
    every inventory as SG does. ``fade = 0``: no fade (tests).
    """
    nc = f.shape[-1]
    inner = (Ellipsis, slice(1, nc - 2))          # faces 2..nc-2 among the interior faces 1..nc-1
    # values and gradients side by side, (..., 2, N, nc-3): half the calls of two sums
    both = weights[0] * f[..., None, :, 0:nc - 3]
    for c in range(1, 4):
        both += weights[c] * f[..., None, :, c:nc - 3 + c]
    values, gradients = both[..., 0, :, :], both[..., 1, :, :]
    va, vb = values[..., pairs.a, :], values[..., pairs.b, :]
    central = va * vb
    central *= pe[inner]
    central -= vb * gradients[..., pairs.a, :]
    central += va * gradients[..., pairs.b, :]
    pe2 = pe[inner] * pe[inner]
    pe2 *= pe2
    pe2 *= 1.0 / 16.0
    pe2 += 1.0
    if fade:
        r = occupancy[inner]
        weight = r + fade
        weight *= pe2
        np.divide(r, weight, out=weight)
    else:
        weight = np.reciprocal(pe2, out=pe2)
    central -= bracket[inner]
    central *= weight
    bracket[inner] += central
    return bracket


# --------------------------------------------------------------------------------------
# geometry
# --------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Geometry:
    """Grid factors of the finite volumes, computed once."""

    grid: Grid

    @functools.cached_property
    def widths(self) -> np.ndarray:
        return self.grid.widths

    @functools.cached_property
    def inv_widths(self) -> np.ndarray:
        return 1.0 / self.widths

    @functools.cached_property
    def widths_reversed(self) -> np.ndarray:
        return np.ascontiguousarray(self.widths[::-1])

    @functools.cached_property
    def tail(self) -> np.ndarray:
        """``int_xi^1 dxi`` at faces 0..nc-1."""
        return np.cumsum(self.widths[::-1])[::-1]

    @functools.cached_property
    def inv_spacing(self) -> np.ndarray:
        """Inverse centre spacing at faces 0..nc-1 (face 0: base to centre 0)."""
        return 1.0 / self.grid.spacing

    @functools.cached_property
    def spacing_interior(self) -> np.ndarray:
        """Centre spacing at the interior faces 1..nc-1."""
        return self.grid.spacing[1:]

    @functools.cached_property
    def peclet_pressure_factor(self) -> np.ndarray:
        """At the interior faces 1..nc-1: the centre spacing over ``int dxi / T`` between the two
        centres, over the face's ``T``, ``T = 1 - xi`` the overburden of a uniform phi.

        The cell Peclet numbers take the face's P times this: the integral of ``1/P`` between the
        centres (the segregation velocity over the diffusivity goes as ``1/P``, the shear rate
        cancels), exact for P's profile under a uniform phi, with phi's own variation over one
        spacing a second-order change. The face's P alone misses it by a factor of order one at
        the top face however fine the grid (P falls to zero at the surface: ``ln 3`` against 1 on
        a uniform grid), which left tern-1.5-30's y_com a first-order error in the surface cells.
        """
        centres = self.grid.centres
        overburden_ratio = np.log((1.0 - centres[:-1]) / (1.0 - centres[1:]))
        return self.spacing_interior / overburden_ratio / (1.0 - self.grid.faces[1:-1])


def face_average(values, out=None):
    """Mean of neighbouring cells at faces 0..nc (the end faces copy the end cells), last axis."""
    nc = values.shape[-1]
    out = np.empty(values.shape[:-1] + (nc + 1,)) if out is None else out
    np.add(values[..., 1:], values[..., :-1], out=out[..., 1:-1])
    out[..., 1:-1] *= 0.5
    out[..., 0] = values[..., 0]
    out[..., -1] = values[..., -1]
    return out


def _velocity_gradient(v, geometry: Geometry):
    """``dv/dxi`` at faces 0..nc-1 (v = 0 at the base)."""
    dvs = np.empty(v.shape)
    dvs[..., 0] = v[..., 0]
    np.subtract(v[..., 1:], v[..., :-1], out=dvs[..., 1:])
    dvs *= geometry.inv_spacing
    return dvs


# --------------------------------------------------------------------------------------
# field models: state -> algebraic fields
# --------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class FieldModel:
    """Common part of the field models; see :meth:`fields` for what they return.

    ``fields(f, v, frozen, start, t)`` returns a dict with ``phi_c`` (cells), ``phi_f``, ``P_f``, ``gd``
    (all nc+1 faces, base first, surface last), ``h``, ``dmix_c``, ``dmix_f`` (faces; ends
    copy the end cells), and ``rate``, ``I``, ``mu`` (regularised shear rate, inertial
    number and friction on faces 0..nc-1; the surface face, P = 0, is left out).
    ``t`` (sqrt(d_s/g)) is the time of the state: only :class:`GivenFlow`'s fields depend on it
    (and it adds ``v_c``, the given velocity at the cells); the other models ignore it.
    """

    geometry: Geometry
    diameters: np.ndarray
    theta: float
    params: Mapping[str, float]
    h_min: float
    phi_min: float
    eps: float

    solves_momentum = True
    #: True when the fields of one cell depend on the whole state (h, P): the Jacobian
    #: then freezes them (:meth:`freeze`)
    nonlocal_fields = False
    #: True when the fields depend on the time beside the state (:class:`GivenFlow`)
    time_dependent = False

    @functools.cached_property
    def solid_depth(self) -> float:
        """The layer's solid volume per base area, ``h phi`` integrated (h_min at phi_max), in d_s."""
        return solid_depth_at_rest(self.h_min, self.params["phi_max"])

    def mixture_diameters(self, f):
        dmix_c = closures.mixture_diameter(f, self.diameters, species_axis=-2)
        return dmix_c, face_average(dmix_c)

    def friction(self, I):
        p = self.params
        return closures.mu_of_I(I, p["mu_s"], p["mu_m"], p["I0"])

    def freeze(self, fl, copies: int):
        """What :meth:`fields` may hold fixed for ``copies`` perturbed states (None: nothing)."""
        return None

    def uniform_fields(self, f, v):
        """Fields of a layer whose phi, h and P never change (:class:`PrescribedVelocity`, :class:`FixedPhi`)."""
        phi_val, h, P_f = self.uniform_pressure_constants
        batch = f.shape[:-2]
        nc = self.geometry.grid.cells
        dmix_c, dmix_f = self.mixture_diameters(f)
        gd = self.face_shear_rates(v, dmix_f, P_f, h)
        rate = closures.regularised_shear_rate(gd[..., :-1], self.eps)
        I = closures.inertial_number(rate, dmix_f[..., :-1], P_f[:-1])
        return {"phi_c": np.full(batch + (nc,), phi_val), "phi_f": np.full(batch + (nc + 1,), phi_val),
                "P_f": np.broadcast_to(P_f, batch + (nc + 1,)), "gd": gd, "h": np.full(batch, h),
                "dmix_c": dmix_c, "dmix_f": dmix_f, "rate": rate, "I": I, "mu": self.friction(I)}

    @functools.cached_property
    def uniform_pressure_constants(self):
        """(phi, h, P_f) of a layer of one phi that never changes (not for :class:`Dilatant`)."""
        phi_val = self.uniform_phi
        h = self.solid_depth / phi_val
        P_f = np.zeros(self.geometry.grid.cells + 1)
        P_f[:-1] = closures.pressure(self.theta, self.params["a"], h * phi_val * self.geometry.tail)
        return phi_val, h, P_f


@dataclasses.dataclass(frozen=True)
class PrescribedVelocity(FieldModel):
    """``model.velocity: steady``: the quasi-steady mu(I) velocity, I = I_ss everywhere, no momentum.

    phi is that of I_ss (dilatancy on) or ``phi_fixed``, so h and P never change.
    """

    dilatancy: bool = False
    phi_fixed: float = 0.6

    solves_momentum = False

    @functools.cached_property
    def steady_inertial_number(self) -> float:
        return closures.steady_inertial_number(self.theta, self.params)

    @property
    def uniform_phi(self) -> float:
        p = self.params
        if self.dilatancy:
            return float(closures.phi_of_I(self.steady_inertial_number, p["phi_max"], p["beta"], self.phi_min))
        return self.phi_fixed

    def fields(self, f, v=None, frozen=None, start=None, t=None):
        return self.uniform_fields(f, v)

    def face_shear_rates(self, v, dmix_f, P_f, h):
        """The inverted mu(I) law at I = I_ss: ``gammadot = I_ss sqrt(P) / d_mix`` at every face."""
        return closures.shear_rate_of_inertial_number(self.steady_inertial_number, dmix_f, P_f)


@dataclasses.dataclass(frozen=True)
class FixedPhi(FieldModel):
    """``model.dilatancy: false``: momentum solved at one ``phi_fixed``, so h and P never change."""

    phi_fixed: float = 0.6

    @property
    def uniform_phi(self) -> float:
        return self.phi_fixed

    def fields(self, f, v, frozen=None, start=None, t=None):
        return self.uniform_fields(f, v)

    def face_shear_rates(self, v, dmix_f, P_f, h):
        """``dv/dy`` at faces 0..nc-1 from the velocity; the surface face copies the one below."""
        gd = np.empty(v.shape[:-1] + (v.shape[-1] + 1,))
        np.multiply(_velocity_gradient(v, self.geometry), 1.0 / h, out=gd[..., :-1])
        gd[..., -1] = gd[..., -2]
        return gd


@dataclasses.dataclass(frozen=True)
class Dilatant(FieldModel):
    """Momentum with ``phi(I)`` (default): phi, P and h follow the state, by fixed-point sweeps
    (warm-started from ``start``, Anderson(1)-accelerated; see the module docstring).

    ``chi_phi`` > 0 (``model.phi_composition``, beyond the paper) makes phi_max that of the
    local composition (:func:`closures.phi_max_of_composition`) at faces 0..nc-1, face values
    of f as for d_mix.
    """

    chi_phi: float = 0.0
    #: sweeps until no face's phi moves by more than this times phi_max (at most max_sweeps);
    #: build_system sets it from the integration's rtol (:func:`sweep_tolerance`)
    sweep_tolerance: float = 1e-7
    max_sweeps: int = 30
    #: Anderson(1) acceleration of the sweeps (False: plain fixed-point sweeps)
    acceleration: bool = True

    nonlocal_fields = True

    def freeze(self, fl, copies: int):
        return {"h": np.full(copies, float(fl["h"])), "P_f": np.repeat(fl["P_f"][None], copies, 0)}

    @functools.cached_property
    def initial_phi(self) -> float:
        """Start of the sweeps: phi of the steady inertial number (the bulk of a flowing layer), else phi_max."""
        p = self.params
        if closures.steady_flow_window(self.theta, p)[0] != "steady":
            return float(p["phi_max"])
        return float(closures.phi_of_I(closures.steady_inertial_number(self.theta, p), p["phi_max"], p["beta"],
                                       self.phi_min))

    def fields(self, f, v, frozen=None, start=None, t=None):
        p = self.params
        geo = self.geometry
        nc = geo.grid.cells
        batch = f.shape[:-2]
        dmix_c, dmix_f = self.mixture_diameters(f)
        dmix_lo = dmix_f[..., :-1]
        dvs = _velocity_gradient(v, geo)
        if self.chi_phi:
            f_lo = face_average(f)[..., :-1]
            phimax_lo = closures.phi_max_of_composition(np.moveaxis(f_lo, -2, 0), self.diameters, p["phi_max"],
                                                        self.chi_phi)
        else:
            phimax_lo = p["phi_max"]
        beta, eps = p["beta"], self.eps

        def phi_lo_of(h, P_lo):
            """Face shear rates, regularised rates, inertial numbers and phi at faces 0..nc-1;
            ``h`` broadcasts against the faces (shape (..., 1))."""
            gd_lo = dvs / h
            rate = closures.regularised_shear_rate(gd_lo, eps)
            I = closures.inertial_number(rate, dmix_lo, P_lo)
            return gd_lo, rate, I, closures.phi_of_I(I, phimax_lo, beta, self.phi_min)

        P_f = np.zeros(batch + (nc + 1,))
        if frozen is not None:
            h = np.asarray(frozen["h"], dtype=float)
            P_f[...] = frozen["P_f"]
            gd_lo, rate, I, phi_lo = phi_lo_of(h[..., None], P_f[..., :-1])
            phi_c = np.empty(batch + (nc,))
            np.add(phi_lo[..., 1:], phi_lo[..., :-1], out=phi_c[..., :-1])
            phi_c[..., :-1] *= 0.5
            phi_c[..., -1] = phi_lo[..., -1]
        else:
            K = self.solid_depth
            if start is not None and np.shape(start) == batch + (nc,):
                phi_c = np.array(start, dtype=float)
            else:
                phi_c = np.full(batch + (nc,), self.initial_phi)
            tolerance = self.sweep_tolerance * p["phi_max"]
            # Anderson(1) acceleration of the sweeps phi_c -> T(phi_c): x+ = T(x) - g (T(x) - T(x-)),
            # g the least-squares step on the residuals r = T(x) - x. The dominant mode of the
            # map (a uniform change of phi) has the multiplier -beta I/phi: plain sweeps
            # oscillate and converge slowly in fast flows; one secant step removes that mode.
            # Written with as few array operations per sweep as the closures allow: at 128
            # cells one sweep is ~40 small numpy calls, and a run makes ~4000 sweeps
            prev_mapped = prev_residual = None
            for sweep in range(self.max_sweeps):
                # int_xi^1 phi dxi (np.add.accumulate: np.cumsum's ufunc, without its Python wrapper)
                S = np.add.accumulate(phi_c[..., ::-1] * geo.widths_reversed, axis=-1)[..., ::-1]
                h = K / S[..., :1]
                P_lo = closures.pressure(self.theta, p["a"], h * S)
                gd_lo, rate, I, phi_lo = phi_lo_of(h, P_lo)
                mapped = np.empty(batch + (nc,))
                np.add(phi_lo[..., 1:], phi_lo[..., :-1], out=mapped[..., :-1])
                mapped[..., :-1] *= 0.5
                mapped[..., -1] = phi_lo[..., -1]          # the surface face copies the one below
                # converged when no face's phi moves by more than the tolerance (times phi_max):
                # a test on h alone (an integral) passed falsely after an extrapolated sweep
                # (tern-2-snb: h off by 0.04 d at t = 40, Newton then failing 7900 times)
                residual = mapped - phi_c
                if np.abs(residual).max() <= tolerance:
                    break
                if prev_mapped is not None and self.acceleration:
                    dr = residual - prev_residual
                    den = (dr * dr).sum(axis=-1, keepdims=True)
                    g = (residual * dr).sum(axis=-1, keepdims=True) / np.where(den > 0.0, den, 1.0)
                    # bounded: g = m/(m - 1) removes a mode of multiplier m; |m| < 0.75 here
                    g = np.minimum(np.maximum(g, -3.0), 0.75)
                    phi_c = mapped - g * (mapped - prev_mapped)
                else:
                    phi_c = mapped
                prev_mapped, prev_residual = mapped, residual
            P_f[..., :-1] = P_lo
            phi_c = mapped
            h = K / (mapped @ geo.widths)
        gd = np.empty(batch + (nc + 1,))
        gd[..., :-1] = gd_lo
        gd[..., -1] = gd_lo[..., -1]
        phi_f = np.empty(batch + (nc + 1,))
        phi_f[..., :-1] = phi_lo
        phi_f[..., -1] = phi_lo[..., -1]
        return {"phi_c": phi_c, "phi_f": phi_f, "P_f": P_f, "gd": gd, "h": h, "dmix_c": dmix_c, "dmix_f": dmix_f,
                "rate": rate, "I": I, "mu": self.friction(I)}


@dataclasses.dataclass(frozen=True)
class GivenFlow(FieldModel):
    """``model.velocity: given``: the flow (h, v and phi in time) read from a table, no momentum.

    At time ``t``: ``h(t)`` linear in time between the two table times that bracket ``t``; v at
    the cell centres ``y_c = h(t) xi_c`` and phi at the centres and at faces 0..nc-1, each linear
    in y within both bracketing times (above the table's highest bin its top value; below the
    lowest bin phi takes the lowest bin's value, v runs linearly to ``v = 0`` at ``y = 0``), then
    linear in time between them. The table's times are validated to span the run
    (:func:`scene.given_flow.read_given_flow`); a ``t`` outside them takes the nearest end.

    From these the recipe of the coupled model (:class:`Dilatant`): ``gd = (dv/dxi)/h`` at faces
    0..nc-1 from the cells' v (:func:`_velocity_gradient`, v = 0 at the base), the surface face
    copying the one below; ``P = G h int_xi^1 phi_c dxi`` at the faces; ``phi_f`` the table's phi
    at faces 0..nc-1 (the surface face copying the one below, as Dilatant's), not the mean of the
    neighbouring cells (Dilatant's faces are where its phi is made, the cells their means); the
    regularised rate, I and mu(I) from the closures with the state's mixture diameter. Only the
    mixture diameter (so I, mu) depends on the state.
    """

    flow: GivenFlowTable | None = None

    solves_momentum = False
    time_dependent = True

    @functools.cached_property
    def tabulated(self) -> dict:
        """The table as arrays, once: times (a list, for the binary search), heights, and per time
        the (y, v) nodes with the no-slip base ``(0, 0)`` in front of the lowest bin, and (y, phi)."""
        flow = self.flow
        yv, vv = [], []
        for y, v in zip(flow.y, flow.v):
            if y[0] > 0.0:
                y, v = np.concatenate([[0.0], y]), np.concatenate([[0.0], v])
            yv.append(np.ascontiguousarray(y))
            vv.append(np.ascontiguousarray(v))
        grid = self.geometry.grid
        return {"t": [float(x) for x in flow.t], "h": np.asarray(flow.h, dtype=float), "y_v": yv, "v": vv,
                "y_phi": [np.ascontiguousarray(y) for y in flow.y], "phi": [np.ascontiguousarray(p) for p in flow.phi],
                # where phi is wanted: the cell centres, then faces 0..nc-1
                "xi_phi": np.concatenate([grid.centres, grid.faces[:-1]])}

    def flow_at(self, t: float):
        """``(h, v_c, phi_c, phi_lo)`` of the given flow at one time: the layer height (d_s), v at
        the cells, phi at the cells and at faces 0..nc-1."""
        tab = self.tabulated
        times = tab["t"]
        k = min(max(bisect.bisect_right(times, t) - 1, 0), len(times) - 2)
        w = min(max((t - times[k]) / (times[k + 1] - times[k]), 0.0), 1.0)
        h = (1.0 - w) * tab["h"][k] + w * tab["h"][k + 1]
        nc = self.geometry.grid.cells
        y_phi = h * tab["xi_phi"]
        y_c = y_phi[:nc]
        v = (1.0 - w) * np.interp(y_c, tab["y_v"][k], tab["v"][k])
        v += w * np.interp(y_c, tab["y_v"][k + 1], tab["v"][k + 1])
        phi = (1.0 - w) * np.interp(y_phi, tab["y_phi"][k], tab["phi"][k])
        phi += w * np.interp(y_phi, tab["y_phi"][k + 1], tab["phi"][k + 1])
        return h, v, phi[:nc], phi[nc:]

    def fields(self, f, v=None, frozen=None, start=None, t=None):
        """The fields at time ``t``: a number, or an array of the batch's shape (one time per state)."""
        if t is None:
            raise ValueError("the given flow's fields depend on the time: pass t")
        geo = self.geometry
        nc = geo.grid.cells
        batch = f.shape[:-2]
        times = np.asarray(t, dtype=float)
        if times.ndim == 0:
            h, v_c, phi_c, phi_lo = self.flow_at(float(times))
            h = np.asarray(h)
        else:
            at = [self.flow_at(float(x)) for x in times.ravel()]
            h = np.array([a[0] for a in at]).reshape(times.shape)
            v_c, phi_c, phi_lo = (np.stack([a[i] for a in at]).reshape(times.shape + (nc,)) for i in (1, 2, 3))
        shape = h.shape
        gd = np.empty(shape + (nc + 1,))
        np.multiply(_velocity_gradient(v_c, geo), 1.0 / h[..., None], out=gd[..., :-1])
        gd[..., -1] = gd[..., -2]
        # int_xi^1 phi dxi at faces 0..nc-1, as Dilatant's sweeps take it
        S = np.add.accumulate(phi_c[..., ::-1] * geo.widths_reversed, axis=-1)[..., ::-1]
        P_f = np.zeros(shape + (nc + 1,))
        P_f[..., :-1] = closures.pressure(self.theta, self.params["a"], h[..., None] * S)
        phi_f = np.empty(shape + (nc + 1,))
        phi_f[..., :-1] = phi_lo
        phi_f[..., -1] = phi_lo[..., -1]
        dmix_c, dmix_f = self.mixture_diameters(f)
        rate = closures.regularised_shear_rate(gd[..., :-1], self.eps)
        I = closures.inertial_number(rate, dmix_f[..., :-1], P_f[..., :-1])
        cells, faces = batch + (nc,), batch + (nc + 1,)
        return {"phi_c": np.broadcast_to(phi_c, cells), "phi_f": np.broadcast_to(phi_f, faces),
                "P_f": np.broadcast_to(P_f, faces), "gd": np.broadcast_to(gd, faces),
                "h": np.array(np.broadcast_to(h, batch)), "dmix_c": dmix_c, "dmix_f": dmix_f,
                "rate": np.broadcast_to(rate, cells), "I": I, "mu": self.friction(I),
                "v_c": np.broadcast_to(v_c, cells)}


# --------------------------------------------------------------------------------------
# transport and momentum
# --------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class SpeciesTransport:
    """Species face fluxes from the closures' pair forces, prefactor and diffusivity."""

    geometry: Geometry
    diameters: np.ndarray
    theta: float
    c: float                      # drag coefficient of the segregation prefactor
    b: float                      # diffusivity coefficient
    pairs: closures.SegregationPairs
    groups: np.ndarray
    #: 2: Scharfetter-Gummel exchanges; 4: blended towards the fourth-order central exchange
    face_order: int = 2

    @property
    def halo(self) -> int:
        """Cells on either side that one cell's rate depends on."""
        return 2 if self.face_order == 4 else 1

    @functools.cached_property
    def scatter(self) -> np.ndarray:
        """(N, P) matrix adding each pair exchange to species a (and subtracting from b)."""
        pr = self.pairs
        S = np.zeros((self.diameters.size, pr.a.size))
        S[pr.a, np.arange(pr.a.size)] = 1.0
        if pr.antisymmetric:
            S[pr.b, np.arange(pr.a.size)] = -1.0
        return S

    @functools.cached_property
    def velocity_scale(self) -> np.ndarray:
        """``cos(theta) d_a^2 / (6 c)`` of each pair's first member, ``(P, 1)`` (closures.segregation_velocity_scale)."""
        return closures.segregation_velocity_scale(self.diameters[self.pairs.a], self.theta, self.c)[:, None]

    @functools.cached_property
    def groups_trivial(self) -> bool:
        return bool(np.array_equal(self.groups, np.eye(self.diameters.size)))

    def face_fluxes(self, f, fl) -> np.ndarray:
        """Species fluxes ``J_i`` (volume fraction x velocity, up positive) at faces 0..nc, ``(..., N, nc+1)``."""
        pr = self.pairs
        h = fl["h"][..., None]
        rate, mu = fl["rate"][..., 1:], fl["mu"][..., 1:]              # interior faces
        P = fl["P_f"][..., 1:-1] * self.geometry.peclet_pressure_factor
        D = closures.diffusivity(rate, fl["dmix_f"][..., 1:-1], self.b)
        dy = h * self.geometry.spacing_interior
        d_over_dy = D / dy
        f_face = f[..., 1:] + f[..., :-1]
        f_face *= 0.5
        F = f_face if self.groups_trivial else np.matmul(self.groups, f_face)
        # the pair's relative segregation velocity u_ab = A_a alpha_ab (A_a = closures.segregation_prefactor:
        # scale_a x mobility), Pe = u dy / D
        pe = closures.pair_alpha(pr, fl["phi_f"][..., 1:-1], F)
        pe *= self.velocity_scale
        pe *= (closures.segregation_mobility(rate, mu, P) * dy / D)[..., None, :]
        fa, fb = f[..., pr.a, :], f[..., pr.b, :]
        up, down = fa[..., :-1] * fb[..., 1:], fa[..., 1:] * fb[..., :-1]
        q = sg_bracket(pe, up, down)
        if self.face_order == 4:
            if self.groups_trivial:
                occupancy = up * down
            else:
                Fc = np.matmul(self.groups, f)
                Fa, Fb = Fc[..., pr.a, :], Fc[..., pr.b, :]
                occupancy = Fa[..., :-1] * Fb[..., 1:] * Fa[..., 1:] * Fb[..., :-1]
            blend_fourth_order(q, f, pe, occupancy, pr, self.reconstruction)
        q = d_over_dy[..., None, :] * q
        J = np.zeros(f.shape[:-1] + (f.shape[-1] + 1,))
        np.matmul(self.scatter, q, out=J[..., 1:-1])
        return J

    @functools.cached_property
    def reconstruction(self) -> np.ndarray:
        """Face-value and (times the centre spacing) face-gradient weights of faces 2..nc-2, ``(4, 2, 1, nc-3)``
        (:func:`blend_fourth_order`)."""
        value_weights, gradient_weights = face_reconstruction(self.geometry.grid)
        gradient_weights = gradient_weights * self.geometry.spacing_interior[1:-1, None]     # faces 2..nc-2
        return np.ascontiguousarray(np.stack([value_weights.T, gradient_weights.T], axis=1)[:, :, None, :])

    def rates(self, f, fl) -> np.ndarray:
        """``df_i/dt`` per cell, ``(..., N, nc)``."""
        J = self.face_fluxes(f, fl)
        dfdt = J[..., :-1] - J[..., 1:]
        dfdt *= (self.geometry.inv_widths / fl["h"][..., None])[..., None, :]
        return dfdt


def momentum_rate(fl, geometry: Geometry, theta: float) -> np.ndarray:
    """``dv/dt = sin(theta) + (1/(h phi)) dtau/dxi`` per cell; ``tau = 0`` at the surface face."""
    tau = closures.shear_stress(fl["mu"], fl["P_f"][..., :-1], fl["gd"][..., :-1], fl["rate"])
    dtau = np.empty(tau.shape)
    np.subtract(tau[..., 1:], tau[..., :-1], out=dtau[..., :-1])
    np.negative(tau[..., -1], out=dtau[..., -1])
    dtau *= geometry.inv_widths
    dtau /= fl["h"][..., None] * fl["phi_c"]
    dtau += math.sin(theta)
    return dtau


# --------------------------------------------------------------------------------------
# the system
# --------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class System:
    """State layout, right-hand side and Jacobian of one run; built once by :func:`build_system`."""

    grid: Grid
    diameters: np.ndarray
    theta: float
    params: Mapping[str, float]
    h_min: float
    field_model: FieldModel
    transport: SpeciesTransport
    evolved: np.ndarray           # indices of the species in the state
    left_out: int | None          # species reconstructed as 1 - sum (N-1 mode)
    #: the Newton matrix with the dilatancy's pressure and depth coupling
    #: (:meth:`ColouredJacobian.bordered`; ``model.numerics.dilatancy_jacobian: exact``)
    exact_dilatancy: bool = False

    @property
    def n_species(self) -> int:
        return self.diameters.size

    @property
    def solve_momentum(self) -> bool:
        return self.field_model.solves_momentum

    def time_keywords(self, t) -> dict:
        """``{"t": t}`` for a field model whose fields depend on the time, else ``{}``: what
        :meth:`rhs` is called with, so that the time-independent models' calls stay as they were."""
        return {"t": t} if self.field_model.time_dependent else {}

    @property
    def n_vars(self) -> int:
        return self.evolved.size + (1 if self.solve_momentum else 0)

    @property
    def size(self) -> int:
        return self.n_vars * self.grid.cells

    @functools.cached_property
    def all_evolved(self) -> bool:
        return self.left_out is None and np.array_equal(self.evolved, np.arange(self.n_species))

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

    def fields(self, f, v, frozen=None, start=None, t=None):
        """The algebraic fields of a state (see :class:`FieldModel`); ``start``: phi of a nearby state;
        ``t``: its time (sqrt(d_s/g); needed by :class:`GivenFlow` only)."""
        return self.field_model.fields(f, v, frozen, start, t=t)

    # -- right-hand side --------------------------------------------------------------
    def rhs(self, y: np.ndarray, frozen=None, return_fields: bool = False, start=None, t=None):
        """Time derivative of the state (any leading batch shape).

        ``start``: cell phi of a nearby state (the previous call's ``fields["phi_c"]``), where
        the dilatancy sweeps begin (:class:`Dilatant`); the result does not depend on it
        beyond the sweeps' tolerance. ``t``: the time of the state (sqrt(d_s/g)), on which
        only a :class:`GivenFlow`'s fields depend.
        """
        f, v = self.unpack(y)
        fl = self.fields(f, v, frozen, start, t=t)
        dfdt = self.transport.rates(f, fl)
        out = np.empty(y.shape[:-1] + (self.grid.cells, self.n_vars))
        ne = self.evolved.size
        out[..., :ne] = np.swapaxes(dfdt if self.all_evolved else dfdt[..., self.evolved, :], -1, -2)
        if self.solve_momentum:
            out[..., ne] = momentum_rate(fl, self.transport.geometry, self.theta)
        out = out.reshape(y.shape)
        return (out, fl) if return_fields else out

    @property
    def bordered_jacobian(self) -> bool:
        """Whether :meth:`jacobian` is the bordered one: :attr:`exact_dilatancy` on a layer whose
        h and P follow the state (a dilatant one)."""
        return self.exact_dilatancy and self.field_model.nonlocal_fields

    def jacobian(self, y: np.ndarray, start=None, t=None):
        """Banded finite-difference Jacobian (see :class:`ColouredJacobian`; ``start`` and ``t`` as for
        :meth:`rhs`): a csc matrix, or with :attr:`bordered_jacobian` a
        :class:`continuum.newton.BorderedLinearisation`."""
        if self.bordered_jacobian:
            return self.colouring.bordered(y, start, t=t)
        return self.colouring.matrix(y, start, t=t)

    @functools.cached_property
    def colouring(self) -> "ColouredJacobian":
        return ColouredJacobian(self)


class ColouredJacobian:
    """Banded finite-difference Jacobian of a :class:`System` from one batched RHS evaluation.

    Columns are coloured by (cell mod 3, variable), so ``3 n_vars`` perturbed states give
    every entry (mod 5 and ``5 n_vars`` with the fourth-order exchanges, whose cells reach two
    cells either side: :attr:`SpeciesTransport.halo`); the unperturbed state rides in the same
    batch. Nonlocal fields (pressure and layer height of :class:`Dilatant`) are frozen at
    ``y``'s values: the weak nonlocal coupling through dilatancy is left out, which changes
    Newton's convergence rate, not the solution.

    The difference step is ``1e-7 max(|y|, 1e-3)``: small next to the yield kink of ``tau``
    (``gd ~ eps``, i.e. velocity differences ``eps h dxi``, ~1e-7 on a thin layer or a fine
    grid). A step of 1e-7 spanned the kink, Newton failed on the start from rest, and a 5 d
    layer at 144 cells took 18000 RHS evaluations instead of 1000.
    """

    def __init__(self, system: System):
        self.system = system
        nv, nc = system.n_vars, system.grid.cells
        n = nv * nc
        cols_all = np.arange(n)
        halo = system.transport.halo
        width = 2 * halo + 1
        self.column_color = (cols_all // nv % width) * nv + cols_all % nv
        # column j (cell j // nv) holds the rows of the cells within the halo, in order
        cell = cols_all // nv
        lo = np.maximum(cell - halo, 0) * nv
        count = (np.minimum(cell + halo, nc - 1) + 1) * nv - lo
        self.cols = np.repeat(cols_all, count)
        first = np.cumsum(count) - count
        self.rows = np.repeat(lo, count) + np.arange(self.cols.size) - np.repeat(first, count)
        self.row_color = self.column_color[self.cols]
        self.colors = width * nv
        self.shape = (n, n)
        # the CSC structure once (the pattern is column-major already: sorted by column, then row)
        self.indices = self.rows.astype(np.int32)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(self.cols, minlength=n))]).astype(np.int32)

    def values(self, y: np.ndarray, start=None, t=None) -> np.ndarray:
        """Entries on the pattern ``(rows, cols)`` (``t``: the state's time, as for :meth:`System.rhs`)."""
        system = self.system
        model = system.field_model
        frozen = None
        if model.nonlocal_fields:
            f, v = system.unpack(y)
            frozen = model.freeze(system.fields(f, v, start=start, t=t), self.colors + 1)
        D, step, _ = self._differences(y, frozen, self.colors + 1, t=t)
        return D[self.row_color, self.rows] / step[self.cols]

    def _differences(self, y, frozen, copies: int, return_fields: bool = False, t=None):
        """RHS differences of ``copies - 1`` states against the last (``y``), the first
        :attr:`colors` of them with the state's columns perturbed by colour; ``frozen`` (fields
        held per copy, or None) may perturb the others; ``t`` the time of every copy. Returns
        ``(D, step, fields or None)``."""
        system = self.system
        step = 1e-7 * np.maximum(1e-3, np.abs(y))
        Y = np.repeat(y[None, :], copies, axis=0)
        Y[self.column_color, np.arange(system.size)] += step
        at = system.time_keywords(t)
        F, fields = system.rhs(Y, frozen=frozen, return_fields=True, **at) if return_fields else (
            system.rhs(Y, frozen=frozen, **at), None)
        D = F[:-1] - F[-1]
        if system.all_evolved and system.n_species > 1:
            # every column's species rows sum to zero exactly (sum_i df_i/dt = 0 for any state,
            # pressure and depth), so that Newton's corrections keep sum_i f_i = 1 to round-off:
            # the difference noise (~1e-9 relative) would otherwise leak into sum f at the size
            # of each correction
            cells = D.reshape(copies - 1, system.grid.cells, system.n_vars)
            ns = system.n_species
            cells[..., ns - 1] = -cells[..., : ns - 1].sum(axis=-1)
        return D, step, fields

    def matrix(self, y: np.ndarray, start=None, t=None) -> sparse.csc_matrix:
        return sparse.csc_matrix((self.values(y, start, t=t), self.indices, self.indptr), shape=self.shape)

    # -- the dilatancy's coupling, linearised exactly (model.numerics.dilatancy_jacobian: exact) -----
    #: cells on either side of face k whose rates the pressure at face k reaches (at most cells
    #: k-2 .. k+1); the faces' pressures are perturbed in colours mod 2 PRESSURE_REACH + 1
    PRESSURE_REACH = 2

    @functools.cached_property
    def _bordered_pattern(self):
        """Positions of the blocks of :meth:`bordered` in one csc pattern of the unknowns ``z``
        (per cell its state variables, then the overburden ``S_k = int_xi_k^1 phi`` at its lower face)."""
        system = self.system
        nv, nc = system.n_vars, system.grid.cells
        stride = nv + 1
        n, m = nv * nc, stride * nc
        state_z = (np.arange(n) // nv) * stride + np.arange(n) % nv
        face_z = np.arange(nc) * stride + nv
        reach = self.PRESSURE_REACH
        # phi of cell c from state column j (cells within one of j's)
        j_cells = np.arange(n) // nv
        phi_y = [(j, c) for j in range(n) for c in range(j_cells[j] - 1, j_cells[j] + 2) if 0 <= c < nc]
        phi_y = np.array(phi_y)
        # rates of state rows from the pressure at face k; phi of cells k-1, k from it
        p_rows = np.array([(k, i) for k in range(nc) for c in range(k - reach, k + reach)
                           if 0 <= c < nc for i in range(c * nv, (c + 1) * nv)])
        p_phi = np.array([(k, c) for k in range(nc) for c in (k - 1, k) if 0 <= c < nc])
        blocks = {
            "rate_state": (state_z[self.rows], state_z[self.cols]),
            "phi_state": (face_z[phi_y[:, 1]], state_z[phi_y[:, 0]]),
            "rate_pressure": (state_z[p_rows[:, 1]], face_z[p_rows[:, 0]]),
            "phi_pressure": (face_z[p_phi[:, 1]], face_z[p_phi[:, 0]]),
            "diagonal": (np.arange(m), np.arange(m)),
            "overburden_step": (face_z[:-1], face_z[1:]),
        }
        rows = np.concatenate([r for r, _ in blocks.values()])
        cols = np.concatenate([c for _, c in blocks.values()])
        key = cols * m + rows
        unique, where = np.unique(key, return_inverse=True)
        pattern = sparse.csc_matrix((np.zeros(unique.size), unique % m, np.concatenate(
            [[0], np.cumsum(np.bincount(unique // m, minlength=m))])), shape=(m, m))
        offsets = np.cumsum([0] + [r.size for r, _ in blocks.values()])
        slots = {name: where[a:b] for name, a, b in zip(blocks, offsets[:-1], offsets[1:])}
        return {"pattern": pattern, "slots": slots, "state_z": state_z, "face_z": face_z,
                "phi_y": phi_y, "p_rows": p_rows, "p_phi": p_phi, "m": m}

    def bordered(self, y: np.ndarray, start=None, t=None):
        """The Jacobian with the dilatancy's pressure and depth coupling, as a
        :class:`continuum.newton.BorderedLinearisation`.

        :meth:`values` freezes h and P; here the fields' dependence on them is linearised too:
        with the overburden ``S_k = int_xi_k^1 phi`` at the faces as auxiliary unknowns (one
        per cell, interleaved with the state), ``dS_k - dS_k+1 - w_k dphi_k = 0``, ``dP_k =
        G (h dS_k + S_k dh)`` and the depth ``h = K / S_0`` as the border unknown, the system
        stays banded. The blocks are differences from one batched RHS: the state's colours (as
        :meth:`values`), each face's frozen pressure (colours mod ``2 PRESSURE_REACH + 1``) and
        the frozen depth; phi of every perturbed copy comes with its rates.
        """
        system = self.system
        model = system.field_model
        p = model.params
        nc, n = system.grid.cells, system.size
        pat = self._bordered_pattern
        f, v = system.unpack(y)
        fl = system.fields(f, v, start=start, t=t)
        h = float(fl["h"])
        P = np.array(fl["P_f"][:nc], dtype=float)
        G = closures.pressure_factor(system.theta, p["a"])
        S = P / (G * h)
        K = model.solid_depth
        w = model.geometry.widths
        p_colours = 2 * self.PRESSURE_REACH + 1
        copies = self.colors + p_colours + 2                 # state colours, pressure colours, depth, base
        frozen = model.freeze(fl, copies)
        p_step = 1e-7 * np.maximum(P, 1e-12)
        faces = np.arange(nc)
        frozen["P_f"][self.colors + faces % p_colours, faces] += p_step
        h_step = 1e-7 * h
        frozen["h"][-2] += h_step
        D, step, fields = self._differences(y, frozen, copies, return_fields=True, t=t)
        dphi = fields["phi_c"][:-1] - fields["phi_c"][-1]
        c0, c1 = self.colors, self.colors + p_colours
        rate_state = D[self.row_color, self.rows] / step[self.cols]
        jy, cy = pat["phi_y"][:, 0], pat["phi_y"][:, 1]
        phi_state = dphi[self.column_color[jy], cy] / step[jy]
        kp, ip = pat["p_rows"][:, 0], pat["p_rows"][:, 1]
        rate_pressure = D[c0 + kp % p_colours, ip] / p_step[kp]
        kq, cq = pat["p_phi"][:, 0], pat["p_phi"][:, 1]
        phi_pressure = dphi[c0 + kq % p_colours, cq] / p_step[kq]
        rate_depth = D[c1] / h_step
        phi_depth = dphi[c1] / h_step
        # the dense parts (every face's pressure times S_k, and the depth) go to the border column
        rate_border = np.bincount(ip, weights=rate_pressure * (G * S[kp]), minlength=n) + rate_depth
        phi_border = np.bincount(cq, weights=phi_pressure * (G * S[kq]), minlength=nc) + phi_depth
        slots, size = pat["slots"], pat["pattern"].nnz
        a0 = np.bincount(slots["diagonal"], minlength=size).astype(float)
        a0 += np.bincount(slots["overburden_step"], weights=np.full(nc - 1, -1.0), minlength=size)
        a0 += np.bincount(slots["phi_state"], weights=-w[cy] * phi_state, minlength=size)
        a0 += np.bincount(slots["phi_pressure"], weights=-w[cq] * G * h * phi_pressure, minlength=size)
        a1 = np.bincount(slots["rate_state"], weights=rate_state, minlength=size)
        a1 += np.bincount(slots["rate_pressure"], weights=G * h * rate_pressure, minlength=size)
        m = pat["m"]
        u0, u1 = np.zeros(m), np.zeros(m)
        u1[pat["state_z"]] = rate_border
        u0[pat["face_z"]] = -w * phi_border
        return BorderedLinearisation(pattern=pat["pattern"], a0=a0, a1=a1, u0=u0, u1=u1,
                                     border_index=int(pat["face_z"][0]), border_value=K / S[0] ** 2,
                                     state_index=pat["state_z"])


def sweep_tolerance(rtol: float) -> float:
    """Change of phi (relative to phi_max) at which the dilatancy sweeps stop, for an integration at ``rtol``.

    ``1e-5 rtol`` (1e-9 at the default rtol 1e-4), at most 1e-7 and at least 1e-13: the
    algebraic solve must be far below the integration's tolerance, or BDF's Newton iterations
    see its scatter (the sweeps start from the previous state's phi) and fail. A fixed 1e-7
    cost tern-1.5-30 at rtol 1e-6 to t = 1500 2766 RHS and 193 Jacobians instead of 1976 and
    122; at rtol 1e-4 1e-9 takes 764 RHS against 795 for 1e-7.
    """
    return float(min(1e-7, max(1e-13, 1e-5 * rtol)))


def build_system(scene, grid: Grid | None = None, h_min: float | None = None) -> System:
    """Turn a resolved :class:`scene.Scene` into a :class:`System`; the field model is chosen here."""
    model = scene.model
    num = model["numerics"]
    grid = grid or stretched_grid(num["cells"], num["surface_refinement"])
    geometry = Geometry(grid)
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
    phi_fixed = float(model["phi_fixed"] if model["phi_fixed"] is not None else params["phi_max"])
    h_min = float(h_min if h_min is not None else scene.depth)
    common = dict(geometry=geometry, diameters=d, theta=scene.theta, params=params, h_min=h_min,
                  phi_min=float(model["phi_min"]), eps=float(model["shear_rate_regularisation"]))
    if model["velocity"] == "given":
        field_model = GivenFlow(**common, flow=read_given_flow(model["given_flow"], str(scene.origin),
                                                               run_start(scene.data), scene.t_end))
    elif model["velocity"] != "solve":
        field_model = PrescribedVelocity(**common, dilatancy=bool(model["dilatancy"]), phi_fixed=phi_fixed)
    elif not model["dilatancy"]:
        field_model = FixedPhi(**common, phi_fixed=phi_fixed)
    else:
        field_model = Dilatant(**common, chi_phi=float(params["chi_phi"]) if model["phi_composition"] else 0.0,
                               sweep_tolerance=sweep_tolerance(float(num["rtol"])))
    pairs = closures.segregation_pairs(d, params, scene.theta, lift, pair_rows,
                                       model=model["segregation_force"])
    transport = SpeciesTransport(geometry=geometry, diameters=d, theta=scene.theta, c=float(params["c"]),
                                 b=float(params["b"]), pairs=pairs, groups=groups,
                                 face_order=num["face_order"])
    return System(grid=grid, diameters=d, theta=scene.theta, params=params, h_min=h_min, field_model=field_model,
                  transport=transport, evolved=evolved, left_out=left_out,
                  exact_dilatancy=num["dilatancy_jacobian"] == "exact")
