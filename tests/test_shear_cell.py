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
from analysis.calibration.settings import Settings
from analysis.calibration.shear import analyse_shear_run, read_wall_record
from lammps_inputs import contact as ct
from analysis.calibration.shear import read_lees_edwards_record
from lammps_inputs.shear_deck import (build_lees_edwards_layout, build_shear_deck, build_shear_layout, plan_shear_deck,
                                       run_shear_deck, wall_monolayer)
from continuum.closures import inertial_number, mixture_diameter
from scene.shear import wall_velocity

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
    assert mixture_diameter([0.5, 0.5], [2.0, 1.0]) == 1.5
    assert wall_velocity(0.1, 10, 8, 1.5) == pytest.approx(cell.velocity / 1.5)
    # the velocity shears the gap at the target I (the closure's definition of I)
    assert inertial_number(cell.velocity / 8, 1.0, 10) == pytest.approx(0.1, rel=1e-14)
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
    # the moving top wall passes the frame checks as one rigid slab; one of its spheres out of
    # the slab (0.5 d_s in y, a damaged frame) is refused naming that sphere
    from analysis.dem.runs import RunError
    from scene.dump import dump_files
    from tests.test_damaged_frames import rewrite_frame

    first, last = meta["shear"]["top_ids"]
    _, last_frame = dump_files(tmp_path)[-1]

    def lift_one(atoms):
        atoms.loc[atoms["id"] == first + 3, "y"] += 0.5
        return atoms

    rewrite_frame(last_frame, lift_one)
    with pytest.raises(RunError, match=f"atom {first + 3}: frozen base: moved 0.5"):
        analyse_shear_run([tmp_path], ["S"], [1.0], sc.t_end, settings)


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


# -- Lees-Edwards cells (boundaries: lees-edwards): periodic in x, y, z, no walls
TINY_LE = {**TINY, "name": "tiny-le",
           "shear": {"boundaries": "lees-edwards", "walls": None, "pressure": 10, "gap": 5, "box": [5, 5],
                     "inertial_number": 0.1, "strain": 2.5, "t_min": 6, "t_compress": 3},
           "dem": {"sampling": {"stress": False, "thermo_interval": 0.1}}}


def _periodic_overlaps(pos, d, box):
    delta = pos[:, None, :] - pos[None, :, :]
    for k in range(3):
        delta[..., k] -= box[k] * np.round(delta[..., k] / box[k])
    dist = np.sqrt(np.einsum("ijk,ijk->ij", delta, delta)) + np.eye(len(pos)) * 1e9
    return int((dist < 0.5 * (d[:, None] + d[None, :]) - 1e-9).sum())


@pytest.mark.parametrize("species", [[{"name": "S", "d": 1.0, "fraction": 1.0}],
                                     [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]])
def test_lees_edwards_layout_fills_a_periodic_box_without_overlap(species):
    data = {**TINY_LE, "species": species, "shear": {**TINY_LE["shear"], "box": [8, 8], "gap": 8}}
    sc = scene.load_scene(data)
    lay = build_lees_edwards_layout(sc, 4)
    assert lay.n_bottom == lay.n_top == 0 and lay.box[0] == 8 and lay.box[2] == 8
    assert sum(lay.counts) == len(lay.positions)
    # no overlap across any periodic face, y included (the top layer clears the bottom's image)
    assert _periodic_overlaps(lay.positions, lay.diameters, lay.box) == 0
    # everything inside the box, loose: the barostat compresses it to about phi_max x gap
    assert (lay.positions >= 0).all() and (lay.positions < np.array(lay.box)).all()
    assert lay.box[1] > sc.shear.gap


@pytest.mark.lammps
def test_tiny_lees_edwards_cell_imposes_its_shear_rate_and_normal_stress(tmp_path):
    """A 143-sphere Lees-Edwards cell (about 90 000 steps): the barostat holds sigma_yy = P, the
    box shears at the deck's rate (to the box's breathing), and the cell's mu, I and phi are
    finite and near what the chutes find at I ~ 0.1."""
    sc = scene.load_scene(TINY_LE)
    meta = build_shear_deck(sc, 1, tmp_path)
    assert meta["n_atoms"]["flowing"] == 143 and meta["n_atoms"]["base"] == 0
    text = (tmp_path / "in.shear").read_text()
    assert "boundary        p p p" in text and "fix             grav" not in text
    assert "fix             shear all deform 1 xy erate 0.316227766017 remap v flip yes" in text
    run_shear_deck(tmp_path, out=io.StringIO())
    rec = read_lees_edwards_record(tmp_path)
    late = rec[rec["t"] >= 0.5 * sc.t_end]
    print(f"sigma_yy/P - 1: mean {late['sigma_yy'].mean() / 10.0 - 1:.2g}, worst record "
          f"{(late['sigma_yy'] / 10.0 - 1).abs().max():.2g}; gammadot / the deck's - 1: "
          f"{late['gammadot'].mean() / sc.shear.shear_rate - 1:.3g}")
    # the barostat: sigma_yy = P over the sheared stage's second half, each row within 5 %
    assert late["sigma_yy"].mean() == pytest.approx(10.0, rel=2e-3)
    assert (late["sigma_yy"] / 10.0 - 1).abs().max() < 0.05
    # the shear rate: the deck's, times height0/height (the tilt rate is fixed, the height breathes)
    assert late["gammadot"].mean() == pytest.approx(sc.shear.shear_rate, rel=0.03)
    summary, prof, _ = analyse_shear_run([tmp_path], ["S"], [1.0], sc.t_end, Settings())
    assert summary["boundaries"] == "lees-edwards" and abs(summary["sigma_yy_rel"]) < 2e-3
    pt = summary["point"]
    assert 0.3 < pt["mu"] < 0.6 and 0 < pt["mu_se"] < 0.05
    assert pt["I"] == pytest.approx(sc.shear.target_I, rel=0.15)
    assert 0.5 < pt["phi"] < 0.62 and pt["n_blocks"] == 4
    # normal stress differences: P below sigma_yy, as in the chutes (P/sigma_yy = 1 - a tan(theta))
    assert 0.85 < summary["P_over_sigma_yy"] < 1.0
    assert len(prof) == 1 and bool(prof["bulk"].iloc[0])


def _fake_lees_edwards_run(tmp_path, mu_of_t, rows=200, nan_row=None):
    """A Lees-Edwards deck written for real, its record made up: sigma_yy = P, mu(t) as given."""
    import json

    sc = scene.load_scene(TINY_LE)
    meta = build_shear_deck(sc, 1, tmp_path)
    t = np.linspace(0.0, sc.t_end, rows)
    p_lammps = 10.0 * ct.DENSITY
    pxy = -np.array([mu_of_t(x) for x in t]) * p_lammps
    volume = meta["shear"]["solid_volume"] / 0.58
    record = np.column_stack([np.arange(rows), t, np.full(rows, p_lammps), np.full(rows, p_lammps),
                              np.full(rows, p_lammps), pxy, np.full(rows, volume), np.full(rows, 5.0),
                              np.full(rows, sc.shear.shear_rate)])
    if nan_row is not None:
        record[nan_row, 5] = np.nan
    np.savetxt(tmp_path / "shear.txt", record, header="TimeStep v_t ...")
    meta["complete"] = True
    (tmp_path / "dem.json").write_text(json.dumps(meta))
    (tmp_path / "finished.txt").write_text(f"finished step {meta['end_step']} time {sc.t_end}\n")
    return sc


def test_lees_edwards_point_is_the_records_stress_and_a_drift_is_not_steady(tmp_path):
    sc = _fake_lees_edwards_run(tmp_path / "flat", lambda t: 0.45)
    summary, _, _ = analyse_shear_run([tmp_path / "flat"], ["S"], [1.0], sc.t_end, Settings())
    pt = summary["point"]
    assert summary["state"] == "steady"
    assert pt["mu"] == pytest.approx(0.45, rel=1e-9) and pt["phi"] == pytest.approx(0.58, rel=1e-9)
    assert pt["I"] == pytest.approx(sc.shear.shear_rate / math.sqrt(10.0), rel=1e-9)
    # mu falling by half over the window: not steady, named by what drifted
    sc = _fake_lees_edwards_run(tmp_path / "drift", lambda t: 0.45 * (1 - 0.9 * t / sc.t_end))
    summary, _, _ = analyse_shear_run([tmp_path / "drift"], ["S"], [1.0], sc.t_end, Settings())
    assert summary["state"].startswith("mu ") and summary["state"] != "steady"


def test_a_damaged_lees_edwards_record_is_refused_not_averaged(tmp_path):
    from analysis.dem.runs import RunError

    sc = _fake_lees_edwards_run(tmp_path, lambda t: 0.45, nan_row=150)
    with pytest.raises(RunError, match="shear.txt: <file>: non-finite values"):
        analyse_shear_run([tmp_path], ["S"], [1.0], sc.t_end, Settings())
