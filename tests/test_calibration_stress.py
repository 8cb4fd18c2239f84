"""Stress binning of synthetic configurations: a known per-atom stress field comes back per bin."""

import numpy as np

from analysis.dem.binning import Bins, slab_pieces, slab_volumes
from analysis.calibration.stress import bin_stress

DENSITY = 6 / np.pi


def random_spheres(n, rng, top=10.0, lx=8.0):
    y = rng.uniform(0.5, top - 0.5, n)
    r = rng.choice([0.5, 0.75], n)
    return y, r, lx * lx


def test_pieces_add_up_to_each_sphere_and_match_slab_volumes():
    rng = np.random.default_rng(0)
    y, r, _ = random_spheres(300, rng)
    bins = Bins.covering(10.0, 0.37)
    atom, col, piece = slab_pieces(y, r, bins)
    assert np.allclose(np.bincount(atom, piece, minlength=y.size), 4 / 3 * np.pi * r ** 3, rtol=1e-12)
    vol, _ = slab_volumes(y, r, np.zeros(y.size, int), 1, bins)
    assert np.allclose(np.bincount(col, piece, minlength=bins.n + 2), vol[0])


def test_uniform_per_atom_stress_gives_that_stress_times_phi_in_every_bin():
    """Per-atom stress x volume = -p V_i (LAMMPS sign) and shear s V_i: bins get p phi and s phi."""
    rng = np.random.default_rng(1)
    y, r, area = random_spheres(400, rng)
    vol = 4 / 3 * np.pi * r ** 3
    p = np.array([3.0, 5.0, 4.0])
    shear = 1.5
    sv = np.column_stack([-p[0] * vol, -p[1] * vol, -p[2] * vol, shear * vol])
    bins = Bins.covering(10.0, 0.5)
    vel = np.zeros((y.size, 3))
    phi_s, v, stress, contact = bin_stress(y, r, np.zeros(y.size, int), 1, vel, sv, bins, area, DENSITY)
    phi = phi_s[0]
    for k in range(3):
        assert np.allclose(stress[k], p[k] * phi / DENSITY, rtol=1e-10)
    assert np.allclose(stress[3], shear * phi / DENSITY, rtol=1e-10)
    assert np.allclose(stress, contact)                       # at rest: no kinetic part
    # solid fraction is the exact slab volume
    ref, _ = slab_volumes(y, r, np.zeros(y.size, int), 1, bins)
    assert np.allclose(phi, ref[0, 1:-1] / (area * 0.5))


def test_kinetic_stress_counts_fluctuations_not_the_streaming_motion():
    rng = np.random.default_rng(2)
    y, r, area = random_spheres(400, rng)
    bins = Bins.covering(10.0, 1.0)
    sv = np.zeros((y.size, 4))
    # a uniform streaming velocity: no kinetic stress at all
    vel = np.tile([3.0, 0.0, 0.0], (y.size, 1))
    phi_s, v, stress, _ = bin_stress(y, r, np.zeros(y.size, int), 1, vel, sv, bins, area, DENSITY)
    phi = phi_s[0]
    assert np.allclose(stress, 0, atol=1e-12) and np.allclose(v[phi > 0], 3.0)
    # streaming plus +-u in y on pairs at the same height: Pyy = rho_p phi u^2, no shear stress
    y2, r2 = np.repeat(y, 2), np.repeat(r, 2)
    u = 0.4
    vel2 = np.column_stack([np.full(y2.size, 3.0), np.tile([u, -u], y.size), np.zeros(y2.size)])
    phi2_s, _, stress2, _ = bin_stress(y2, r2, np.zeros(y2.size, int), 1, vel2, np.zeros((y2.size, 4)), bins, area,
                                       DENSITY)
    phi2 = phi2_s[0]
    assert np.allclose(stress2[1], phi2 * u ** 2, rtol=1e-10)   # rho_p = 1 in model units
    assert np.allclose(stress2[[0, 2, 3]], 0, atol=1e-12)
    # base spheres (not flowing) carry contact stress but no mass
    phi3_s, _, stress3, _ = bin_stress(y, r, np.full(y.size, -1), 1, vel, sv, bins, area, DENSITY)
    phi3 = phi3_s[0]
    assert np.allclose(phi3, 0) and np.allclose(stress3, 0)


def test_species_solid_fractions_add_up():
    rng = np.random.default_rng(3)
    y, r, area = random_spheres(300, rng)
    sp = (r > 0.6).astype(int)
    bins = Bins.covering(10.0, 0.5)
    phi_s, *_ = bin_stress(y, r, sp, 2, np.zeros((y.size, 3)), np.zeros((y.size, 4)), bins, area, DENSITY)
    ref, _ = slab_volumes(y, r, sp, 2, bins)
    assert np.allclose(phi_s, ref[:, 1:-1] / (area * 0.5))
