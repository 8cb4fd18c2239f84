"""Exact sphere-slab volumes: analytic values, whole spheres, lattices, shear and layers."""

import numpy as np
import pytest
from scipy.integrate import quad

from analysis.dem.binning import Bins, cap_volume, slab_volume, slab_volumes
from analysis.dem.synthetic import simple_cubic


def test_cap_volume_analytic():
    r = 0.75
    assert cap_volume(np.array(-r), r) == 0.0
    assert cap_volume(np.array(r), r) == pytest.approx(4 / 3 * np.pi * r ** 3, rel=1e-15)
    assert cap_volume(np.array(0.0), r) == pytest.approx(2 / 3 * np.pi * r ** 3, rel=1e-15)
    # a cap of height a: pi a^2 (3r - a) / 3
    a = 0.3
    assert cap_volume(np.array(a - r), r) == pytest.approx(np.pi * a ** 2 * (3 * r - a) / 3, rel=1e-14)


def test_slab_volume_matches_quadrature():
    y, r = 0.37, 1.1
    for lo, hi in [(-2, 0.1), (0.1, 0.6), (0.6, 5.0), (-0.5, 0.9)]:
        ref, _ = quad(lambda s: np.pi * max(r * r - (s - y) ** 2, 0.0), lo, hi, points=[y - r, y + r])
        assert slab_volume(y, r, lo, hi) == pytest.approx(ref, rel=1e-10, abs=1e-14)


def test_a_sphere_cut_by_bins_gives_back_its_whole_volume():
    rng = np.random.default_rng(4)
    n = 2000
    y = rng.uniform(1.5, 8.5, n)
    r = rng.uniform(0.2, 1.5, n)
    bins = Bins.covering(10.0, 0.37)
    vol, _ = slab_volumes(y, r, np.arange(n), n, bins)
    np.testing.assert_allclose(vol.sum(axis=1), 4 / 3 * np.pi * r ** 3, rtol=1e-12)
    assert np.all(vol[:, 0] == 0) and np.all(vol[:, -1] == 0)     # nothing outside the bins
    # each piece is the analytic slab volume
    e = bins.edges
    k = 7
    np.testing.assert_allclose(vol[k, 1:-1], slab_volume(y[k], r[k], e[:-1], e[1:]), rtol=1e-12, atol=1e-15)


def test_volume_outside_the_bins_is_kept_in_overflow_entries():
    bins = Bins(0.0, 0.5, 4)
    vol, _ = slab_volumes(np.array([0.1, 1.9]), np.array([0.5, 0.5]), np.array([0, 1]), 2, bins)
    assert vol[0, 0] == pytest.approx(slab_volume(0.1, 0.5, -1, 0))
    assert vol[1, -1] == pytest.approx(slab_volume(1.9, 0.5, 2, 3))
    assert vol.sum() == pytest.approx(2 * np.pi / 6)


@pytest.mark.parametrize("width", [0.5, 1.0, 0.25])
def test_simple_cubic_lattice_of_unit_spheres_gives_pi_over_6(width):
    c = simple_cubic(6, 10, 5)
    bins = Bins.covering(10.0, width)
    vol, _ = slab_volumes(c[:, 1], np.full(len(c), 0.5), np.zeros(len(c), int), 1, bins)
    phi = vol[0, 1:-1] / (6 * 5 * width)
    if width == 0.25:
        # quarter-diameter bins are not symmetric about the lattice planes: pairs are
        phi = 0.5 * (phi[0::2] + phi[1::2])
    np.testing.assert_allclose(phi, np.pi / 6, rtol=1e-12)


def test_shear_flow_gives_back_its_velocity_profile():
    gdot, w = 0.4, 0.5
    # centres on a fine, evenly spaced set of heights: each interior bin sees a set of
    # centres symmetric about its middle, so its mass-weighted velocity is gdot * y_mid
    y = (np.arange(400) + 0.5) * (10.0 / 400)
    r = np.full(y.size, 0.5)
    bins = Bins.covering(10.0, w)
    vol, mom = slab_volumes(y, r, np.zeros(y.size, int), 1, bins, weights=gdot * y)
    v = mom[0, 1:-1] / vol[0, 1:-1]
    interior = (bins.centres > 1.0) & (bins.centres < 9.0)
    np.testing.assert_allclose(v[interior], gdot * bins.centres[interior], rtol=1e-12)


def test_layered_mixture_gives_back_its_concentration_steps():
    # three species in layers [0,4), [4,8), [8,12) of a simple cubic lattice of unit spheres
    c = simple_cubic(5, 12, 5)
    species = (c[:, 1] // 4).astype(int)
    bins = Bins.covering(12.0, 0.5)
    vol, _ = slab_volumes(c[:, 1], np.full(len(c), 0.5), species, 3, bins)
    f = vol[:, 1:-1] / vol[:, 1:-1].sum(axis=0)
    expected = np.zeros_like(f)
    for s in range(3):
        expected[s, (bins.centres >= 4 * s) & (bins.centres < 4 * (s + 1))] = 1.0
    np.testing.assert_allclose(f, expected, atol=1e-14)
    np.testing.assert_allclose(vol[:, 1:-1].sum(axis=0) / (25 * 0.5), np.pi / 6, rtol=1e-12)


def test_negative_channel_is_left_out():
    bins = Bins.covering(4.0, 0.5)
    vol, _ = slab_volumes(np.array([1.0, 2.0]), np.array([0.5, 0.5]), np.array([-1, 0]), 1, bins)
    assert vol.sum() == pytest.approx(np.pi / 6)
