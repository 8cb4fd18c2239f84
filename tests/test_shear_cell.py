"""The plane-shear cell (kind: shear): the scene's checks and a tiny real LAMMPS run.

The run (269 atoms: 229 flowing spheres between two rough walls of 20 spheres each, about
100 000 steps) must impose what its deck says: the top wall moves at V, the flowing spheres
press on it with the load P, the same per-atom binning as the chutes finds sigma_yy = P and
a uniform tau through the bulk, the bulk velocity profile is close to a straight line and
mu = |tau|/P is positive and finite, near the target I.
"""

import io
import math

import numpy as np
import pytest

import scene
from analysis.calibration import Settings
from analysis.shear import analyse_shear_run, read_wall_record
from lammps_inputs import contact as ct
from lammps_inputs.shear_deck import (build_shear_deck, build_shear_layout, plan_shear_deck, run_shear_deck,
                                       wall_monolayer)
from scene.shear import mixture_diameter, wall_velocity

TINY = {"name": "tiny", "kind": "shear", "species": [{"name": "S", "d": 1.0, "fraction": 1.0}],
        "shear": {"pressure": 10, "gap": 8, "box": [5, 5], "inertial_number": 0.1, "strain": 2, "t_min": 6,
                  "t_compress": 3, "frames": 20},
        "model": {"parameter_set": "default"},
        "dem": {"sampling": {"stress": True, "thermo_interval": 0.1}}}


def test_shear_scene_derives_velocity_and_duration():
    sc = scene.load_scene(TINY)
    cell = sc.shear
    # V = I sqrt(P/rho_p) gap / d_mix = 0.1 * sqrt(10) * 8 / 1
    assert cell.velocity == pytest.approx(0.1 * math.sqrt(10) * 8)
    # strain 2 over a gap of 8 at V = 2.53: 6.32 time units (above t_min = 6)
    assert sc.t_end == pytest.approx(2 * 8 / cell.velocity)
    assert cell.dump_interval == pytest.approx(sc.t_end / 20)
    # a 50/50 2:1 binary: d_mix = 1.5 slows the wall by 1.5
    assert mixture_diameter([2.0, 1.0], [0.5, 0.5]) == 1.5
    assert wall_velocity(0.1, 10, 8, 1.5) == pytest.approx(cell.velocity / 1.5)
    # a resolved scene (with its derived t_end) reads back the same
    again = scene.resolve_mapping({k: v for k, v in sc.to_dict().items() if k != "variant"})
    assert again.t_end == sc.t_end


def test_wall_monolayer_leaves_no_hole_for_a_sphere():
    rng = np.random.default_rng(3)
    pos = wall_monolayer((6.0, 6.0), 1.0, 0.5, rng)
    assert len(pos) == 36 and pos[:, 1].min() >= 0 and pos[:, 1].max() <= 0.5
    # the widest point of the plane away from every wall centre (periodic) is closer than d:
    # no sphere of diameter 1 passes
    g = np.linspace(0, 6, 121)
    gx, gz = np.meshgrid(g, g)
    dx = np.abs(gx.ravel()[:, None] - pos[None, :, 0])
    dz = np.abs(gz.ravel()[:, None] - pos[None, :, 2])
    dx, dz = np.minimum(dx, 6 - dx), np.minimum(dz, 6 - dz)
    assert np.sqrt(dx ** 2 + dz ** 2).min(axis=1).max() < 1.0


def test_deck_load_is_P_times_area():
    plan = plan_shear_deck(scene.load_scene(TINY), 1)
    # P (rho_p g d_s) * rho_p (6/pi m_s/d_s^3) * Lx Lz, shared by the top wall's spheres
    assert plan.load_per_sphere * plan.layout.n_top == pytest.approx(10 * 6 / math.pi * 25)
    assert plan.pairs == tuple(ct.contact_law(scene.load_scene(TINY).dem["contact"]).pairs([1.0], 1.0))


@pytest.mark.lammps
def test_tiny_shear_cell_imposes_its_velocity_and_pressure(tmp_path):
    sc = scene.load_scene(TINY)
    meta = build_shear_deck(sc, 1, tmp_path)
    assert meta["n_atoms"] == {"flowing": 229, "base": 40, "bottom_wall": 20, "top_wall": 20}
    run_shear_deck(tmp_path, out=io.StringIO())
    settings = Settings()
    summary, prof, _ = analyse_shear_run([tmp_path], ["S"], [1.0], sc.t_end, settings)
    cell = sc.shear
    wall = summary["wall"]
    # the wall: its speed is V to round-off, the flowing spheres press on it with P
    assert wall["v_top_rel"] == pytest.approx(0.0, abs=1e-5)
    assert abs(wall["sigma_wall_rel"]) < 0.03
    # the per-atom binning of the chutes: sigma_yy = P and a uniform tau across the bulk
    b = prof[prof["bulk"].astype(bool)]
    assert len(b) >= 4
    assert b["sigma_yy"].mean() == pytest.approx(cell.pressure, rel=0.05)
    assert b["tau"].std() / b["tau"].mean() < 0.15
    # ... and tau matches the shear stress on the wall
    assert b["tau"].mean() == pytest.approx(wall["tau_wall"], rel=0.1)
    # a linear velocity profile in the bulk
    lin = summary["linearity"]
    assert lin["r2"] > 0.98 and lin["max_deviation"] < 0.05
    # mu = |tau|/P positive and finite, I near the target (the walls slip a little)
    assert 0.2 < summary["mu"] < 1.0 and math.isfinite(summary["mu"])
    assert 0.5 * cell.target_I < summary["I"] < 1.5 * cell.target_I
    assert 0.5 < summary["phi"] < 0.64
    rec = read_wall_record(tmp_path)
    # a row per thermo interval (0.1) to the end of the run: each the mean of its samples
    assert 0 <= sc.t_end - rec["t"].iloc[-1] < 2 * 0.1 + 1e-9
    assert len(rec) == pytest.approx(sc.t_end / 0.1, abs=2)


def test_mixture_layout_has_no_overlap_and_sits_between_the_walls():
    sc = scene.load_scene("config/calibration/shear/ternary.yaml", case="I0.1")
    lay = build_shear_layout(sc, 2)
    n = lay.n_flowing
    assert lay.counts == (24, 81, 648) and lay.n_bottom == lay.n_top == 144
    pos, d = lay.positions, lay.diameters
    lx, lz = lay.box[0], lay.box[2]
    delta = pos[:n, None, :] - pos[None, :n, :]
    delta[..., 0] -= lx * np.round(delta[..., 0] / lx)
    delta[..., 2] -= lz * np.round(delta[..., 2] / lz)
    dist = np.sqrt(np.einsum("ijk,ijk->ij", delta, delta)) + np.eye(n) * 1e9
    assert (dist >= 0.5 * (d[:n, None] + d[None, :n])).all()
    bottom_top = (pos[n:n + lay.n_bottom, 1] + 0.5 * d[n:n + lay.n_bottom]).max()
    top_low = (pos[n + lay.n_bottom:, 1] - 0.5 * d[n + lay.n_bottom:]).min()
    assert (pos[:n, 1] - 0.5 * d[:n] > bottom_top).all() and (pos[:n, 1] + 0.5 * d[:n] < top_low).all()
    # loose (about 0.3 solids) but not a tall lattice: the lid falls about one gap
    assert lay.top_surface_y - lay.bottom_surface_y < 2.5 * sc.shear.gap


def test_deck_text_has_the_cell_boundaries_and_the_load(tmp_path):
    build_shear_deck(scene.load_scene(TINY), 1, tmp_path)
    text = (tmp_path / "in.shear").read_text()
    assert "boundary        p s p" in text and "fix             grav" not in text     # no gravity
    assert "fix             load top aveforce NULL -23.87324146" in text
    assert "fix             slide top setforce 0.0 NULL 0.0" in text
    assert "velocity        top set 2.52982212813" in text
