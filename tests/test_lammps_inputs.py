"""lammps_inputs without running LAMMPS: contact formulas, particle counts, deck text, bad input."""

import dataclasses
import copy
import math
import subprocess
import sys

import numpy as np
import pytest

import scene
import lammps_inputs as li
from lammps_inputs.layout import build_layout
from scene.solids import sphere_volume


def dem_scene(**changes):
    data = {
        "name": "tern", "theta": 25, "depth": 15, "t_end": 1000,
        "species": [{"name": "L", "d": 1.5, "fraction": 1 / 3}, {"name": "M", "d": 1.25, "fraction": 1 / 3},
                    {"name": "S", "d": 1.0, "fraction": 1 / 3}],
        "dem": {},
    }
    data.update(changes)
    return scene.load_scene(data)


def test_damping_gives_restitution_analytically():
    # integrate m x'' + eta m x' + k x = 0 from contact to separation; the exit speed over the
    # entry speed is e (the dashpot force is kept even when it pulls, as LAMMPS's hooke does)
    kn, m, e = 2e5, 0.5, 0.88
    eta = li.pair_damping(kn, m, e)
    zeta = li.damping_ratio(e)
    assert zeta == pytest.approx(0.0407, abs=1e-4)
    omega = math.sqrt(kn / m)
    w_d = omega * math.sqrt(1 - zeta ** 2)
    t_c = li.collision_time(kn, m, e)
    assert t_c == pytest.approx(math.pi / w_d)
    assert t_c == pytest.approx(4.97e-3, rel=1e-3)   # docs/dem.md, small-small
    # analytic solution x(t) = exp(-zeta w t) sin(w_d t) / w_d (unit entry speed)
    v_exit = -math.exp(-zeta * omega * t_c)
    assert -v_exit == pytest.approx(e, rel=1e-12)
    assert eta == pytest.approx(2 * zeta * omega)


def test_pair_table_covers_every_pair_with_its_own_mass():
    pairs = li.pair_table([3.0, 2.0, 1.0], 1.0, {"kn": 2e5, "kt_over_kn": 2 / 7, "friction": 0.5, "restitution": 0.88})
    keys = {(p.i, p.j) for p in pairs}
    assert keys == {(1, 1), (1, 2), (1, 3), (2, 2), (2, 3), (3, 3), (1, 4), (2, 4), (3, 4), (4, 4)}
    by = {(p.i, p.j): p for p in pairs}
    assert by[(3, 3)].m_eff == pytest.approx(0.5)          # two small spheres, m_s = 1
    assert by[(1, 4)].m_eff == pytest.approx(27.0)         # large on the frozen base: its own mass
    assert by[(1, 1)].damping < by[(3, 3)].damping
    assert all(p.kt == pytest.approx(2e5 * 2 / 7) for p in pairs)
    dt = li.time_step(pairs, 50)
    assert dt <= by[(3, 3)].collision_time / 50 and (1 / dt) == pytest.approx(round(1 / dt))


@pytest.mark.parametrize("fractions,sizes", [
    ((1 / 3, 1 / 3, 1 / 3), (1.5, 1.25, 1.0)),
    ((0.2, 0.7, 0.1), (2.0, 1.5, 1.0)),
    ((1 / 3, 1 / 3, 1 / 3), (3.0, 2.0, 1.0)),
    ((0.25, 0.25, 0.25, 0.25), (2.0, 1.5, 1.25, 1.0)),
])
def test_particle_counts_match_fractions_within_one_particle(fractions, sizes):
    for volume in (300.0, 900.0, 5000.0):
        counts = li.particle_counts(fractions, sizes, volume)
        placed = float(np.asarray(counts) @ sphere_volume(sizes))
        # |N_i - f_i V'/v_i|: how many particles each species is off the scene's fraction
        assert np.all(np.abs(np.asarray(counts) - np.asarray(fractions) * placed / sphere_volume(sizes)) <= 1.0)
        assert placed == pytest.approx(volume, rel=0.05)


def test_small_variant_layout_is_contact_free_and_arranged():
    sc = dem_scene().at_variant("small")
    for init in ("mixed", "snb", "lnb"):
        s = sc.with_changes(init=init)
        lay = build_layout(s, seed=3)
        flow = lay.types <= 3
        pos, d = lay.positions[flow], lay.diameters[flow]
        # no two flowing spheres touch, also across the periodic x and z boundaries
        delta = pos[:, None, :] - pos[None, :, :]
        for k, L in ((0, lay.box[0]), (2, lay.box[2])):
            delta[..., k] -= L * np.round(delta[..., k] / L)
        dist = np.sqrt((delta ** 2).sum(-1)) + np.eye(len(pos)) * 1e9
        assert np.all(dist > 0.5 * (d[:, None] + d[None, :]))
        assert lay.positions[flow, 1].min() > lay.positions[~flow, 1].max() + 1.0
        y_large = pos[d == 1.5, 1].mean()
        y_small = pos[d == 1.0, 1].mean()
        if init == "snb":
            assert y_small < y_large
        elif init == "lnb":
            assert y_large < y_small
        else:
            assert abs(y_large - y_small) < 0.15 * np.ptp(pos[:, 1])
    # the default DEM variant: 8 x 8 base, 15 deep
    assert lay.box[0] == 8 and lay.box[2] == 8
    assert 0.64 * 900 < sum(lay.counts) < 0.64 * 1200


def test_deck_is_commented_and_complete(tmp_path):
    sc = dem_scene(theta=24).at_variant("small")
    info = li.build_deck(sc, 7, tmp_path)
    chute = (tmp_path / "in.chute").read_text() + (tmp_path / "in.settle").read_text()
    assert "include         in.settle" in chute and "fix             pour_drag flow viscous" in chute
    for needed in ("pair_style      granular", "include         in.contact", "fix             freeze base freeze",
                   "neigh_modify    exclude type 4 4", "reset_timestep  0", "include         in.flow",
                   "comm_modify     vel yes", "boundary        p fm p"):
        assert needed in chute
    flow = (tmp_path / "in.flow").read_text()
    assert "vector 0.406736643075800 -0.913545457642601 0" in flow.replace("0.4067366430758 ", "0.406736643075800 ")
    assert f"run             {info.end_step} upto" in flow
    assert "fix             floor flow wall/gran granular hooke" in flow   # nothing slips out under the base
    assert "id type radius x y z vx vy vz" in flow
    contact = (tmp_path / "in.contact").read_text()
    assert contact.count("pair_coeff") == 10 and "damping mass_velocity" in contact
    assert f"timestep        {info.dt:.12g}" in contact
    meta = li.read_meta(tmp_path)
    assert meta["complete"] is False and meta["base_type"] == 4 and meta["tilt_step"] == 0
    assert [s["type"] for s in meta["species"]] == [1, 2, 3]
    assert meta["box"][0] == 8 and meta["box"][2] == 8 and meta["theta"] == 24
    assert info.end_step * info.dt == pytest.approx(400, rel=1e-6)
    data = (tmp_path / "data.init").read_text()
    assert f"{info.n_flowing + info.n_base_dropped} atoms" in data and "4 atom types" in data


def _with_dem(sc, **dem):
    data = copy.deepcopy(dict(sc.data))
    data["dem"].update(dem)
    return dataclasses.replace(sc, data=data)


@pytest.mark.parametrize("make,field", [
    (lambda: dem_scene(species=[{"name": "L", "d": 2, "fraction": 0.5}, {"name": "S", "d": 1, "fraction": 0.4}]),
     "species"),
    (lambda: dem_scene(dem={"base": [5, 5]}), "dem.base"),
    (lambda: dem_scene(dem={"small": {"base": [5, 10]}}), "dem.small.base"),
    (lambda: dem_scene(theta=50), "theta"),
    (lambda: dem_scene(theta=0), "theta"),
    (lambda: dem_scene(theta=-5), "theta"),
])
def test_bad_scenes_fail_when_loaded(make, field):
    with pytest.raises(scene.SceneError) as err:
        make()
    assert err.value.field == field and field in str(err.value)


@pytest.mark.parametrize("alter,field", [
    (lambda s: dataclasses.replace(s, data={**s.data, "species": [dict(x, fraction=0.3) for x in s.data["species"]]}),
     "species"),
    (lambda s: _with_dem(s, base=[4.0, 10.0]), "dem.base"),
    (lambda s: dataclasses.replace(s, data={**s.data, "theta": 46.0}), "theta"),
    (lambda s: dataclasses.replace(s, data={**s.data, "depth": 2.5}), "depth"),
    (lambda s: _with_dem(s, settle={"max_time": 3.0, "ke_per_particle": 1e-6}), "dem.settle.max_time"),
    (lambda s: dataclasses.replace(s, data={**s.data, "init": {"table": "x.csv"}}), "init"),
])
def test_bad_input_fails_before_anything_is_written(tmp_path, alter, field):
    # scenes altered after loading are checked again by build_deck itself
    sc = alter(dem_scene().at_variant("small"))
    with pytest.raises(scene.SceneError) as err:
        li.build_deck(sc, 1, tmp_path / "run")
    assert err.value.field == field
    assert not (tmp_path / "run").exists()


def test_too_few_particles_names_depth(tmp_path):
    # 3 x 3 largest diameters wide and 2 deep: too few large spheres to represent 1/3
    sc = scene.load_scene({"name": "thin", "theta": 25, "depth": 6, "t_end": 100,
                           "species": [{"name": "L", "d": 3, "fraction": 0.1}, {"name": "S", "d": 1, "fraction": 0.9}],
                           "dem": {"base": [12, 12], "small": {"base": [12, 12], "depth": 6}}})
    with pytest.raises(scene.SceneError, match="too few particles") as err:
        li.build_deck(sc.at_variant("small"), 1, tmp_path)
    assert err.value.field == "depth"


def test_cli_bad_scene_exits_with_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\ntheta: 60\ndepth: 15\nt_end: 100\n"
                   "species: [{name: S, d: 1, fraction: 1}]\ndem: {}\n")
    proc = subprocess.run([sys.executable, "-m", "lammps_inputs", str(bad), "-o", str(tmp_path / "o")],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "theta" in proc.stderr
    assert not (tmp_path / "o").exists()


def test_start_shear_only_in_the_small_variant(tmp_path):
    # the paper's layers start from rest; the small variant's thin layer is set shearing at the tilt
    li.build_deck(dem_scene().at_variant("paper"), 1, tmp_path / "paper")
    assert "velocity        flow set" not in (tmp_path / "paper" / "in.chute").read_text()
    li.build_deck(dem_scene(dem={"small": {"start_shear": 0.5}}).at_variant("small"), 1, tmp_path / "small")
    chute = (tmp_path / "small" / "in.chute").read_text()
    tilt = chute.index("reset_timestep  0")
    shear = chute.index("velocity        flow set v_v_start NULL NULL sum yes")
    assert shear < tilt and "variable        v_start atom 0.5*(y>v_base_surface_y)*" in chute   # saved in the t = 0 restart
    with pytest.raises(scene.SceneError, match="start_shear"):
        dem_scene(dem={"start_shear": -1.0})


def test_plan_holds_the_deck_numbers_and_writes_nothing(tmp_path, monkeypatch):
    from lammps_inputs.deck import plan_deck

    monkeypatch.chdir(tmp_path)
    sc = dem_scene(dem={"sampling": {"dump_interval": 2.5, "stress": True}}).at_variant("small")
    plan = plan_deck(sc, 3)
    assert list(tmp_path.iterdir()) == []
    small_pair = next(p for p in plan.pairs if (p.i, p.j) == (3, 3))
    assert plan.collision_time == small_pair.collision_time                # the small pair is the fastest
    assert plan.dt == 1.0 / math.ceil(50 / small_pair.collision_time)
    assert plan.steps.dump == round(2.5 / plan.dt) and plan.steps.end == round(400 / plan.dt)
    assert plan.outputs.columns[-4:] == ("c_satom[1]", "c_satom[2]", "c_satom[3]", "c_satom[4]")
    assert plan.base_type == 4 and plan.flow_types == "1 2 3" and len(plan.pairs) == 10
    # the wall sees a base sphere alone (frozen wall): its own mass (the default base sphere is the
    # largest species', d = 1.5: 1.5^3 m_s), the law's restitution damping
    assert plan.wall.m_eff == pytest.approx(1.5 ** 3)
    assert plan.wall.damping == pytest.approx(li.pair_damping(2e5, 1.5 ** 3, 0.88))


def test_comment_lines_are_no_wider_than_the_deck(tmp_path):
    from lammps_inputs.deck import COMMENT_WIDTH

    # long names and many species make the longest generated comments
    species = [{"name": f"species{k}", "d": 1.0 + 0.25 * k, "fraction": 0.2} for k in range(5)]
    li.build_deck(dem_scene(species=species, dem={"small": {"start_shear": 1.0}}).at_variant("small"), 1, tmp_path)
    for name in ("in.chute", "in.flow", "in.contact", "in.resume"):
        widths = [len(line) for line in (tmp_path / name).read_text().splitlines() if line.lstrip().startswith("#")]
        assert widths and max(widths) <= COMMENT_WIDTH, name


class Hertzian:
    """A stand-in second contact law: only what ``ContactLaw`` asks, with its own pair_coeff words."""

    collision_steps = 40.0

    def pairs(self, diameters, base_d):
        return li.pair_table(diameters, base_d, {"kn": 1e5, "kt_over_kn": 0.5, "friction": 0.4, "restitution": 0.9})

    def wall(self, d):
        return li.PairCoeff(0, 0, 1.0, 1e5, 5e4, 1.0, 0.4, 0.0)

    def time_step(self, pairs):
        return 1e-4

    def pair_args(self, pair):
        return f"hertz/material {pair.kn:g} 0.9 0.3 tangential mindlin NULL 1.0 {pair.friction:g}"

    def comment(self):
        return ["Contact law: Hertzian (test stand-in)."]

    def settings(self):
        return {"kn": 1e5}


def test_a_contact_law_is_one_class(tmp_path):
    from lammps_inputs.deck import plan_deck, write_deck

    info = write_deck(plan_deck(dem_scene().at_variant("small"), 1, law=Hertzian()), tmp_path)
    contact = (tmp_path / "in.contact").read_text()
    assert contact.startswith("# Contact law: Hertzian (test stand-in).\n")
    assert contact.count("hertz/material 100000 0.9 0.3") == 10 and "hooke" not in contact
    assert "timestep        0.0001" in contact and info.dt == 1e-4
    flow = (tmp_path / "in.flow").read_text()
    assert "wall/gran granular hertz/material 100000" in flow and "hooke" not in flow


@pytest.mark.parametrize("d, layers, top_from", [(1.0, 1.0, 0.0), (1.5, 2.0, 1.5), (2.0, 2.0, 2.0)])
def test_base_surface_is_the_top_layers_mean_top(tmp_path, d, layers, top_from):
    """The model's y = 0 and the flowing spheres' floor come from the base's top layer only
    (centres within one base diameter of the cut at layers x d): a two-layer base's surface is
    its upper layer's, not the mean of both layers (which put y = 0 about one d_s too low)."""
    sc = dem_scene(dem={"base_roughness": {"d": d, "layers": layers}}).at_variant("small")
    li.build_deck(sc, 1, tmp_path)
    settle = (tmp_path / "in.settle").read_text()
    assert f"region          base_top_layer block INF INF {top_from:g} INF INF INF" in settle
    assert f"region          above_base block INF INF {layers * d:g} INF INF INF" in settle
    assert f"variable        base_surface_y equal $(xcm(base_top,y)+{0.5 * d:g})" in settle
    assert "variable        floor_y equal $(xcm(base_top,y))" in settle
    assert "xcm(base,y)" not in settle
