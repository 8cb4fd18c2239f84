"""Closures of the segregation model and the rheology: identities and values from docs/model.md."""

import math

import numpy as np
import pytest

from continuum import closures
from scene import load_parameter_set

#: Yennemadi et al.'s constants from their owner, the default parameter set
YENNEMADI = {k: load_parameter_set("default", "<test>").values[k] for k in ("lambda1", "lambda2", "R1", "R2")}
PARAMS = dict(YENNEMADI, c=3.0)


def test_the_yennemadi_constants_are_the_paper_s():
    assert YENNEMADI == {"lambda1": 20.3, "lambda2": 2.11, "R1": 0.25, "R2": 4.17}


def test_alpha0_values_quoted_in_model_md():
    # docs/model.md open point 1: one subtraction; -0.03 at r = 1, +0.36, +0.33, +0.18 at r = 1.5, 2, 3 (phi = 0.58)
    a0 = closures.alpha0_yennemadi([1.0, 1.5, 2.0, 3.0], 0.58, **YENNEMADI)
    np.testing.assert_allclose(a0, [-0.03, 0.36, 0.33, 0.18], atol=0.005)


def test_smaller_species_relations_match_the_paper():
    d = [2.0, 1.0]
    a0 = closures.alpha0_matrix(d, 0.58, PARAMS)
    k = closures.asymmetry_k(d)
    r = 2.0
    assert k[0, 1] == r and k[1, 0] == pytest.approx(-r / (1 + r))
    assert a0[1, 0] == pytest.approx(-a0[0, 1] * r**2 * (1 + r))
    assert a0[0, 0] == 0.0 and a0[1, 1] == 0.0


@pytest.mark.parametrize("seed", range(20))
def test_segregation_fluxes_sum_to_zero_pointwise(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 11))
    d = np.concatenate(([1.0], 1.0 + 4.0 * rng.random(n - 1)))
    f = rng.dirichlet(np.ones(n), size=50).T
    phi = 0.45 + 0.15 * rng.random(50)
    J = closures.segregation_flux(f, d, phi, math.radians(25), PARAMS, shear_rate=rng.random(50),
                                  mu=0.3 + 0.2 * rng.random(50), pressure=1 + 10 * rng.random(50))
    assert np.max(np.abs(J.sum(axis=0))) <= 1e-14 * np.max(np.abs(J))


def test_largest_rises_smallest_sinks_at_moderate_ratios():
    # the paper's claim, for size ratios where alpha0 > 0 (r up to about 4 at phi = 0.58;
    # beyond, the Yennemadi form turns negative and the claim no longer holds)
    rng = np.random.default_rng(1)
    d = [3.0, 2.2, 1.6, 1.0]
    f = rng.dirichlet(np.ones(4), size=200).T
    J = closures.segregation_flux(f, d, 0.58, math.radians(25), PARAMS, 0.3, 0.45, 5.0)
    assert np.all(J[0] > 0) and np.all(J[-1] < 0)
    assert closures.alpha0_yennemadi(5.0, 0.58, **YENNEMADI) < 0


def test_binary_net_force_reduces_to_paper_form():
    # alpha_L = alpha0_LS (1 + k f_L) f_S for a binary (paper eq. large_flux)
    fL = np.linspace(0, 1, 11)
    f = np.vstack([fL, 1 - fL])
    alpha = closures.net_upward_force(f, [1.5, 1.0], 0.58, PARAMS)
    a0 = closures.alpha0_yennemadi(1.5, 0.58, **YENNEMADI)
    np.testing.assert_allclose(alpha[0], a0 * (1 + 1.5 * fL) * (1 - fL), rtol=1e-13, atol=1e-15)


def test_equal_sizes_are_one_material():
    # a quaternary with two equal medium sizes: each half feels what the ternary medium feels
    f3 = np.array([[0.2], [0.3], [0.5]])
    f4 = np.array([[0.2], [0.1], [0.2], [0.5]])
    a3 = closures.net_upward_force(f3, [2.0, 1.5, 1.0], 0.58, PARAMS)
    a4 = closures.net_upward_force(f4, [2.0, 1.5, 1.5, 1.0], 0.58, PARAMS)
    np.testing.assert_allclose(a4[[0, 1, 3]], a3, rtol=1e-13)
    np.testing.assert_allclose(a4[2], a3[1], rtol=1e-13)


def test_mu_of_I_limits_and_inverse():
    mu_s, mu_m, I0 = 0.342, 0.557, 0.069
    assert closures.mu_of_I(0.0, mu_s, mu_m, I0) == mu_s
    assert closures.mu_of_I(np.inf, mu_s, mu_m, I0) == mu_m
    I = np.array([1e-3, 0.05, 0.3, 2.0])
    np.testing.assert_allclose(closures.inertial_number_of_mu(closures.mu_of_I(I, mu_s, mu_m, I0), mu_s, mu_m, I0), I)
    with pytest.raises(ValueError, match="outside"):
        closures.inertial_number_of_mu(0.6, mu_s, mu_m, I0)


def test_steady_flow_window():
    p = {"mu_s": 0.342, "mu_m": 0.557, "a": 0.0}
    assert closures.steady_flow_window(math.radians(25), p)[0] == "steady"
    assert closures.steady_flow_window(math.radians(15), p)[0] == "static"
    assert closures.steady_flow_window(math.radians(30), p)[0] == "accelerating"
    # a > 0 raises the demanded friction: 28 deg is steady at a = 0, accelerating at a = 0.2
    assert closures.steady_flow_window(math.radians(28), p)[0] == "steady"
    assert closures.steady_flow_window(math.radians(28), dict(p, a=0.2))[0] == "accelerating"


def test_dilatancy_bound_and_diffusivity():
    np.testing.assert_allclose(closures.phi_of_I([0.0, 0.1, 10.0], 0.6, 0.2, 0.45), [0.6, 0.58, 0.45])
    f = np.array([[0.5], [0.5]])
    dmix = closures.mixture_diameter(f, [2.0, 1.0])
    assert dmix[0] == 1.5
    assert closures.diffusivity(-0.2, dmix, 0.041)[0] == pytest.approx(0.041 * 0.2 * 2.25)


def test_forces_declared_affine_in_phi_are_and_pair_alpha_takes_them_so():
    """A force model in AFFINE_IN_PHI is evaluated per pair as intercept + slope phi: the
    declaration must hold (at any ratio and phi), and pair_alpha must equal the model's own
    evaluation at every face, lift and size-group factors included."""
    import dataclasses

    rng = np.random.default_rng(11)
    params = dict(YENNEMADI)
    for force in closures.AFFINE_IN_PHI:
        names = next(n for f, n in closures.DILUTE_FORCES.values() if f is force)
        args = [params[k] for k in names]
        r, phi = rng.uniform(1.0, 4.0, size=50), rng.uniform(0.3, 0.65, size=50)
        zero, one = force(r, 0.0, *args), force(r, 1.0, *args)
        np.testing.assert_allclose(force(r, phi, *args), zero + (one - zero) * phi, rtol=1e-13, atol=1e-13)
    pairs = closures.segregation_pairs([2.0, 1.5, 1.0], params, theta=math.radians(25), lift={"A": 0.6, "B": 0.3})
    assert pairs.affine_in_phi is not None
    generic = dataclasses.replace(pairs, force=lambda r, phi, *a: pairs.force(r, phi, *a))   # not declared affine
    assert generic.affine_in_phi is None
    phi_faces = rng.uniform(0.5, 0.62, size=(2, 17))
    F = rng.dirichlet(np.ones(3), size=(2, 17)).transpose(0, 2, 1)
    np.testing.assert_allclose(closures.pair_alpha(pairs, phi_faces, F), closures.pair_alpha(generic, phi_faces, F),
                               rtol=1e-13, atol=1e-14)
