"""Model closures of Kumawat & Tripathi (docs/model.md), as pure functions of numpy arrays.

Units: lengths in d_s, time in sqrt(d_s/g), stress in rho_p g d_s, so g = rho_p = 1.
Concentration arrays carry the species on their first axis: ``f`` has shape ``(N, ...)``;
all other arguments broadcast against ``f[0]``. Nothing here knows about grids or time.

Segregation (paper eq. generalised_segflux_multi, with docs/model.md open points 1-5)
------------------------------------------------------------------------------
For a pair with ``d_i > d_j``::

    alpha0_ij = phi [1 - l1 exp(-r/R1)] [1 + l2 exp(-r/R2)] - 1        r = d_i/d_j
    k_ij = r,                alpha_ij = alpha0_ij (1 + k_ij F_i)

and for the smaller member ``j``::

    k_ji = -k_ij/(1+k_ij),   alpha0_ji = -alpha0_ij (c_j/c_i) r^2 (1+k_ij)
    alpha_ji = alpha0_ji [1 + k_ji (1 - F_i)]

``F_i`` is the concentration of all species with species i's diameter (open point 2); equal
diameters have ``alpha0 = 0``. The flux of species i is
``J_i = A_i f_i sum_j alpha_ij f_j`` with ``A_i = cos(theta) d_i^2 / (6 c eta)``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable, Mapping, Sequence

import numpy as np

# the mixture diameter and the inertial number are owned by the bottom package (a shear cell
# needs them to be defined); the model and the analysis call them from here
from scene.granular import inertial_number, mixture_diameter, shear_rate_of_inertial_number  # noqa: F401

# --------------------------------------------------------------------------------------
# segregation
# --------------------------------------------------------------------------------------
def alpha0_yennemadi(r, phi, lambda1, lambda2, R1, R2):
    """Dimensionless net upward force on a dilute large intruder, ``r = d_L/d_S >= 1``.

    ``lambda1, lambda2, R1, R2``: Yennemadi et al.'s constants, owned by the parameter sets
    (``scene/parameters/*.yaml``, as the paper gives them: :data:`scene.parameter_sets.PAPER_PARAMETERS`).

    ``F(r) - 1`` with one subtraction (docs/model.md open point 1): about 0 at r = 1 for
    phi ~ 0.6, +0.36 at r = 1.5 for phi = 0.58.
    """
    return phi * yennemadi_shape(r, lambda1, lambda2, R1, R2) - 1.0


def yennemadi_shape(r, lambda1, lambda2, R1, R2):
    """Shape factor ``C(r) = (1 - l1 exp(-r/R1)) (1 + l2 exp(-r/R2))``, so that ``alpha0 = phi C(r) - 1``."""
    r = np.asarray(r, dtype=float)
    return (1.0 - lambda1 * np.exp(-r / R1)) * (1.0 + lambda2 * np.exp(-r / R2))


#: Dilute-limit segregation force models: name -> (alpha0(r, phi, *args), parameter names of
#: args). Another force model is one function here plus its name in the scene schema
#: (``model.segregation_force``).
DILUTE_FORCES = {"yennemadi": (alpha0_yennemadi, ("lambda1", "lambda2", "R1", "R2"))}
#: force models of :data:`DILUTE_FORCES` that are affine in phi (``alpha0 = phi C(r) - 1`` for
#: Yennemadi's): a solver evaluates them per pair as intercept + slope phi, both from the model
#: itself (:attr:`SegregationPairs.affine_in_phi`), instead of the whole force at every face
AFFINE_IN_PHI = frozenset({alpha0_yennemadi})


def lift_factor(r, theta, A, B):
    """Lift correction ``1 + (A - B r) tan(theta)`` of Yennemadi et al. (off by default)."""
    return 1.0 + (A - B * np.asarray(r, dtype=float)) * math.tan(theta)


def size_groups(diameters: Sequence[float], tol: float = 1e-12) -> np.ndarray:
    """``G[i, j] = 1`` where species i and j have the same diameter (one material)."""
    d = np.asarray(diameters, dtype=float)
    return (np.abs(d[:, None] - d[None, :]) <= tol * d.max()).astype(float)


def asymmetry_k(diameters: Sequence[float]) -> np.ndarray:
    """Asymmetry parameters ``k_ij``: ``d_i/d_j`` for i larger, ``-k_ji/(1+k_ji)`` for i smaller, 0 equal."""
    d = np.asarray(diameters, dtype=float)
    ratio = d[:, None] / d[None, :]
    larger = ratio > 1.0 + 1e-12
    smaller = ratio < 1.0 - 1e-12
    k = np.zeros_like(ratio)
    k[larger] = ratio[larger]
    k[smaller] = -(1.0 / ratio[smaller]) / (1.0 + 1.0 / ratio[smaller])
    return k


def alpha0_matrix(diameters, phi, params: Mapping[str, float], theta: float = 0.0,
                  lift: Mapping[str, float] | None = None, model: str = "yennemadi") -> np.ndarray:
    """Dilute-limit forces ``alpha0_ij`` for every ordered pair, shape ``(N, N) + shape(phi)``.

    Larger member from the dilute-limit force ``model`` (:data:`DILUTE_FORCES`; times the lift factor when ``lift`` gives
    ``A`` and ``B``), smaller member from the flux balance, zero for equal diameters.
    """
    d = np.asarray(diameters, dtype=float)
    n = d.size
    phi = np.asarray(phi, dtype=float)
    out = np.zeros((n, n) + phi.shape)
    force, names = DILUTE_FORCES[model]
    for i in range(n):
        for j in range(n):
            if d[i] > d[j] * (1 + 1e-12):
                r = d[i] / d[j]
                a0 = force(r, phi, *(params[k] for k in names))
                if lift is not None:
                    a0 = a0 * lift_factor(r, theta, lift["A"], lift["B"])
                out[i, j] = a0
                # smaller member: alpha0_ji = -alpha0_ij (c_j/c_i) r^2 (1 + k_ij); one drag
                # coefficient for all species (docs/model.md open point 5), so c_j/c_i = 1
                out[j, i] = -a0 * r**2 * (1.0 + r)
    return out


def alpha_matrix(f, diameters, phi, params: Mapping[str, float], theta: float = 0.0,
                 lift: Mapping[str, float] | None = None, groups: np.ndarray | None = None,
                 model: str = "yennemadi") -> np.ndarray:
    """Concentration-dependent ``alpha_ij``, shape ``(N, N, ...)``.

    Parameters
    ----------
    f : array (N, ...)
        Local volume fractions among the solids.
    diameters : sequence of N floats
        Diameters in d_s.
    phi : float or array broadcasting with ``f[0]``
        Local solids fraction (enters ``alpha0``).
    groups : array (N, N), optional
        Same-diameter matrix (:func:`size_groups`); identity treats every species alone
        (the literal own-species reading of the paper).
    """
    f = np.asarray(f, dtype=float)
    d = np.asarray(diameters, dtype=float)
    if groups is None:
        groups = size_groups(d)
    F = np.tensordot(groups, f, axes=1)  # concentration of each species' size group
    a0 = alpha0_matrix(d, np.broadcast_to(phi, f.shape[1:]), params, theta, lift, model)
    k = asymmetry_k(d)
    ratio = d[:, None] / d[None, :]
    extra = (slice(None), slice(None)) + (None,) * (f.ndim - 1)
    larger = (ratio > 1 + 1e-12)[extra]
    kk = k[extra]
    factor_large = 1.0 + kk * F[:, None]          # (1 + k_ij F_i), i larger
    factor_small = 1.0 + kk * (1.0 - F[None, :])  # [1 + k_ij (1 - F_j)], i smaller
    return a0 * np.where(larger, factor_large, factor_small)


@dataclasses.dataclass(frozen=True)
class SegregationPairs:
    """Constants of the ordered pairs ``(a, b)`` whose exchange a solver assembles.

    ``alpha_ab = sign lift alpha0(r, phi) (k0 + k1 X)`` with ``X = F_a`` (a the larger: ``k0 = 1,
    k1 = k_ab``) or ``X = F_b`` (a the smaller: ``k0 = 1 + k_ab, k1 = -k_ab``, i.e.
    ``1 + k_ab (1 - F_b)``); ``sign`` is 1 (a larger), ``-r^2 (1 + r)`` (a smaller, the flux
    balance with one drag coefficient) or 0 (equal sizes). Built by :func:`segregation_pairs`;
    :func:`pair_alpha` evaluates it, and equals :func:`alpha_matrix` entry by entry.
    """

    a: np.ndarray            # (P,) species index of the first member
    b: np.ndarray            # (P,) species index of the second member
    ratio: np.ndarray        # (P,) r = d_large/d_small
    force: Callable          # dilute-limit force alpha0(r, phi, *force_args) (DILUTE_FORCES)
    force_args: tuple        # its parameters
    lift: np.ndarray         # (P,) lift factor (1 where lift is off)
    sign: np.ndarray         # (P,)
    kappa: np.ndarray        # (P,) k_ab
    a_larger: np.ndarray     # (P,) bool
    x_index: np.ndarray      # (P,) species whose size-group concentration X is
    k0: np.ndarray           # (P,)
    k1: np.ndarray           # (P,)
    antisymmetric: bool      # True: each unordered pair once, q_ba = -q_ab

    @functools.cached_property
    def affine_in_phi(self) -> tuple[np.ndarray, np.ndarray] | None:
        """``(alpha0 at phi = 0, alpha0 at 1 minus at 0)`` per pair as (P, 1) columns, from the
        force model itself, where it is affine in phi (:data:`AFFINE_IN_PHI`); else None."""
        if self.force not in AFFINE_IN_PHI:
            return None
        ratio = self.ratio[:, None]
        intercept = self.force(ratio, 0.0, *self.force_args)
        return intercept, self.force(ratio, 1.0, *self.force_args) - intercept

    @functools.cached_property
    def columns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``ratio``, ``k0``, ``k1`` and ``sign lift`` as (P, 1) columns: what :func:`pair_alpha`
        broadcasts against the faces at every call, formed once."""
        return (self.ratio[:, None], self.k0[:, None], self.k1[:, None], (self.sign * self.lift)[:, None])


def segregation_pairs(diameters, params: Mapping[str, float], theta: float = 0.0,
                      lift: Mapping[str, float] | None = None, rows=None,
                      model: str = "yennemadi") -> SegregationPairs:
    """The pairs of a segregation-force assembly and their constants.

    Parameters
    ----------
    diameters : sequence of N floats
    params : mapping with ``lambda1, lambda2, R1, R2``
    theta : float
        Inclination (rad), for the lift factor.
    lift : mapping with ``A``, ``B``, optional
    rows : sequence of int, optional
        None: every unordered pair once, larger member first (``sum_i J_i = 0`` by
        antisymmetry); else each listed species with every other (its own flux row, the
        N-1 formulations).
    model : str
        Dilute-limit force model, a key of :data:`DILUTE_FORCES`.
    """
    d = np.asarray(diameters, dtype=float)
    n = d.size
    if rows is None:
        order = np.argsort(-d, kind="stable")
        rank = np.empty(n, int)
        rank[order] = np.arange(n)
        pairs = [(i, j) for i in range(n) for j in range(n) if rank[i] < rank[j]]
    else:
        pairs = [(int(i), j) for i in rows for j in range(n) if j != i]
    a = np.array([q[0] for q in pairs], dtype=int)
    b = np.array([q[1] for q in pairs], dtype=int)
    r = np.maximum(d[a], d[b]) / np.minimum(d[a], d[b])
    equal = np.abs(r - 1.0) <= 1e-12
    a_larger = d[a] > d[b] * (1 + 1e-12)
    force, names = DILUTE_FORCES[model]
    lift_f = lift_factor(r, theta, lift["A"], lift["B"]) if lift else np.ones_like(r)
    sign = np.where(equal, 0.0, np.where(a_larger, 1.0, -(r**2) * (1.0 + r)))
    kappa = np.where(equal, 0.0, np.where(a_larger, r, -r / (1.0 + r)))
    return SegregationPairs(a=a, b=b, ratio=r, force=force, force_args=tuple(float(params[k]) for k in names),
                            lift=lift_f, sign=sign, kappa=kappa, a_larger=a_larger,
                            x_index=np.where(a_larger, a, b), k0=1.0 + np.where(a_larger, 0.0, kappa),
                            k1=np.where(a_larger, kappa, -kappa), antisymmetric=rows is None)


def pair_alpha(pairs: SegregationPairs, phi, F) -> np.ndarray:
    """``alpha_ab`` of every pair, shape ``(..., P, M)``.

    Parameters
    ----------
    pairs : SegregationPairs
    phi : array (..., M)
        Solids fraction at the M points (faces).
    F : array (..., N, M)
        Size-group concentrations at the points (``groups @ f``).
    """
    ratio, k0, k1, signed_lift = pairs.columns
    phi = np.asarray(phi, dtype=float)[..., None, :]
    if pairs.affine_in_phi is not None:
        intercept, slope = pairs.affine_in_phi
        alpha = slope * phi
        alpha += intercept
    else:
        alpha = pairs.force(ratio, phi, *pairs.force_args)
    alpha *= k0 + k1 * F[..., pairs.x_index, :]
    alpha *= signed_lift
    return alpha


def net_upward_force(f, diameters, phi, params: Mapping[str, float], theta: float = 0.0,
                     lift: Mapping[str, float] | None = None, groups: np.ndarray | None = None,
                     model: str = "yennemadi") -> np.ndarray:
    """``alpha_i = sum_j alpha_ij f_j`` for every species (the paper's alpha_L, alpha_M, alpha_S).

    Its sign is the direction species i moves (up where positive); shape ``(N, ...)``.
    """
    f = np.asarray(f, dtype=float)
    alpha = alpha_matrix(f, diameters, phi, params, theta, lift, groups, model)
    return np.einsum("ij...,j...->i...", alpha, f)


def segregation_prefactor(diameters, theta: float, c: float, shear_rate, mu, pressure) -> np.ndarray:
    """``A_i = rho_p g cos(theta) d_i^2 / (6 c eta)`` with ``eta = mu P / |gammadot|``.

    Written with ``|gammadot| / (mu P)`` so that it is finite (zero) at rest. Shape
    ``(N,) + broadcast shape``; units of velocity.
    """
    rate = segregation_mobility(shear_rate, mu, pressure)
    return segregation_velocity_scale(diameters, theta, c).reshape((-1,) + (1,) * np.ndim(rate)) * rate


def segregation_mobility(shear_rate, mu, pressure):
    """``|gammadot| / (mu P) = 1/eta``: the flow-dependent factor of :func:`segregation_prefactor`."""
    return np.abs(shear_rate) / (mu * pressure)


def segregation_flux(f, diameters, phi, theta: float, params: Mapping[str, float], shear_rate, mu, pressure,
                     lift: Mapping[str, float] | None = None, groups: np.ndarray | None = None,
                     model: str = "yennemadi") -> np.ndarray:
    """Literal per-species segregation flux ``J_i = A_i f_i sum_j alpha_ij f_j`` (volume fraction x velocity).

    ``sum_i J_i = 0`` holds pairwise (docs/model.md open point 4).
    """
    f = np.asarray(f, dtype=float)
    shape = f.shape[1:]
    A = segregation_prefactor(diameters, theta, params["c"], np.broadcast_to(shear_rate, shape),
                              np.broadcast_to(mu, shape), np.broadcast_to(pressure, shape))
    return A * f * net_upward_force(f, diameters, phi, params, theta, lift, groups, model)


def segregation_velocity_scale(diameters, theta: float, c: float) -> np.ndarray:
    """``cos(theta) d_i^2 / (6 c)``: :func:`segregation_prefactor` times ``mu P / |gammadot|``.

    The part of ``A_i`` fixed by the scene (d_s^2; with ``rho_p = g = 1``), computed once.
    """
    return math.cos(theta) * np.asarray(diameters, dtype=float) ** 2 / (6.0 * c)


def diffusivity(shear_rate, d_mix, b: float):
    """``D = b |gammadot| d_mix^2`` (d_s^2 / time)."""
    return b * np.abs(shear_rate) * d_mix**2


# --------------------------------------------------------------------------------------
# rheology
# --------------------------------------------------------------------------------------
def mu_of_I(I, mu_s: float, mu_m: float, I0: float):
    """Jop-Forterre-Pouliquen friction ``mu_s + (mu_m - mu_s)/(1 + I0/I)``.

    Written as ``mu_m - (mu_m - mu_s) I0/(I + I0)``: finite at I = 0 (mu_s) and I = inf (mu_m)
    without special cases, so it is cheap on the solver's hot path.
    """
    I = np.asarray(I, dtype=float)
    return mu_m - (mu_m - mu_s) * I0 / (I + I0)


def inertial_number_of_mu(mu, mu_s: float, mu_m: float, I0: float):
    """Inverse of :func:`mu_of_I`: ``I = I0 (mu - mu_s)/(mu_m - mu)`` for ``mu_s < mu < mu_m``."""
    mu = np.asarray(mu, dtype=float)
    if np.any((mu <= mu_s) | (mu >= mu_m)):
        raise ValueError(f"mu = {mu} outside (mu_s, mu_m) = ({mu_s}, {mu_m}): no steady inertial number")
    return I0 * (mu - mu_s) / (mu_m - mu)


def phi_of_I(I, phi_max: float, beta: float, phi_min: float = -np.inf):
    """Dilatancy law ``phi = phi_max - beta I``, bounded below by ``phi_min`` (reached only at
    large I, the top cells; default no bound: the law itself, as the calibration fits it)."""
    return np.maximum(phi_min, phi_max - beta * np.asarray(I, dtype=float))


def pressure(theta: float, a: float, overburden):
    """Normal pressure ``P = g cos(theta) (1 - a tan(theta)) int_y^h phi dy'`` (rho_p g d_s).

    ``overburden`` is the solid volume per area above the point (d_s); see :func:`pressure_factor`.
    """
    return pressure_factor(theta, a) * np.asarray(overburden, dtype=float)


def shear_stress(mu, pressure, shear_rate, regularised_rate):
    """``tau = mu(I) P gammadot / |gammadot|_eps``: the mu(I) shear stress, regularised at rest."""
    return mu * pressure * shear_rate / regularised_rate


def regularised_shear_rate(shear_rate, eps: float):
    """``|gammadot|_eps = sqrt(gammadot^2 + eps^2)``: the yield jump smoothed over ``eps``."""
    return np.sqrt(shear_rate * shear_rate + eps * eps)


def pressure_factor(theta: float, a: float) -> float:
    """``g cos(theta) (1 - a tan(theta))``: P = this times the overburden solid volume."""
    return math.cos(theta) * (1.0 - a * math.tan(theta))


# the steady-flow window has one owner, the scene validation every entry point runs
from scene.flow import steady_flow_window, stress_ratio  # noqa: E402,F401


def steady_inertial_number(theta: float, params: Mapping[str, float]) -> float:
    """Uniform inertial number of steady chute flow, from ``mu(I) = tan/(1 - a tan)``."""
    return float(inertial_number_of_mu(stress_ratio(theta, params["a"]), params["mu_s"], params["mu_m"], params["I0"]))


def bagnold_velocity(y, h: float, theta: float, params: Mapping[str, float], phi: float, d: float = 1.0):
    """Steady velocity of a monodisperse layer of constant ``phi`` (inverted mu(I) law, no slip).

    ``gammadot = I_ss sqrt(P)/d`` with ``P = G phi (h - y)``, so
    ``v(y) = (2/3) I_ss sqrt(G phi)/d [h^1.5 - (h - y)^1.5]``.
    """
    G = pressure_factor(theta, params["a"])
    I_ss = steady_inertial_number(theta, params)
    y = np.asarray(y, dtype=float)
    return (2.0 / 3.0) * I_ss * math.sqrt(G * phi) / d * (h**1.5 - (h - y) ** 1.5)


def phi_max_of_composition(f, diameters, phi_max: float, chi: float):
    """Composition-dependent random-close packing (beyond the paper; its conclusion asks for it).

    ``phi_max(f) = phi_max + chi sum_{d_i > d_j} f_i f_j (1 - d_j/d_i)``: equal to the
    monodisperse ``phi_max`` for any single size, raised (``chi > 0``) where sizes mix, the
    more the further apart they are. ``f`` has shape ``(N, ...)``; ``chi`` is fitted from the
    DEM mixtures' bulk phi (``analysis.calibration.rheology.fit_phi_composition``).
    """
    f = np.asarray(f, dtype=float)
    d = np.asarray(diameters, dtype=float)
    mix = np.zeros(f.shape[1:])
    for i in range(d.size):
        for j in range(d.size):
            if d[i] > d[j] * (1 + 1e-12):
                mix = mix + f[i] * f[j] * (1.0 - d[j] / d[i])
    return phi_max + chi * mix
