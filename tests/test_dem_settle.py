"""Settling before the tilt, with Debian's LAMMPS for real (issue #11.6): a tiny layered bed
settles below the kinetic-energy threshold with no flowing sphere in the base, into a packing
of a gently poured bed that stays layered; a layer that cannot settle stops the run before the
tilt with the reason; two angles started from one shared bed start from the same positions."""

import numpy as np
import pytest

import lammps_inputs as li
import scene
from lammps_inputs.deck import BED_DUMP, plan_deck, write_bed, write_deck
from lammps_inputs.run import read_setup, run_bed
from scene.dump import dump_files, read_frame
from scene.solids import sphere_volume

pytestmark = pytest.mark.lammps

BINARY = [{"name": "L", "d": 1.5, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]


def tiny_bed_scene(init="snb", theta=26, t_end=0.5, **settle):
    """A 6 x 6 base, 6 deep binary 1.5:1 layer (~150 flowing spheres)."""
    return scene.load_scene({
        "name": "tiny-settle", "theta": theta, "depth": 6, "t_end": t_end, "species": BINARY, "init": init,
        "dem": {"small": {"base": [6, 6], "depth": 6, "t_end": t_end, "start_shear": 0.0},
                "sampling": {"dump_interval": 0.5, "restart_interval": 0.5, "thermo_interval": 0.1},
                "settle": {"max_time": 30, **settle}}}).at_variant("small")


@pytest.fixture(scope="module")
def settled_bed(tmp_path_factory):
    sc = tiny_bed_scene()
    beddir = tmp_path_factory.mktemp("bed")
    write_bed(plan_deck(sc, 1), beddir)
    meta = run_bed(beddir)
    return sc, beddir, meta


def test_tiny_layered_bed_settles_gently_and_stays_out_of_the_base(settled_bed):
    sc, beddir, meta = settled_bed
    setup = read_setup(beddir)
    print("settle record:", meta["settle"], "wall", meta["wall_time_s"])
    assert meta["complete"] and meta["settle"]["settled"]
    assert setup["settle_ke_per_particle"] < sc.dem["settle"]["ke_per_particle"]
    assert setup["n_below_surface"] == 0
    # no flowing centre below the floor plus its radius: a d_s sphere over a gap rests on the
    # floor at the top layer's mean centre height, the surface less the base radius (the
    # default base: spheres of the largest species, d = 1.5), so its centre lies at most
    # r_base - r_s = 0.25 below the surface
    d_base = float(sc.dem["base_roughness"]["d"])
    assert d_base == 1.5
    assert meta["settle"]["lowest_flowing_y"] > -(0.5 * d_base - 0.5 * min(sc.diameters)) - 0.05
    fr = read_frame(beddir / BED_DUMP)
    flowing = fr["type"] < 3
    y = fr["y"][flowing] - setup["base_surface_y"]
    d = 2 * fr["radius"][flowing]
    lx, lz = 6.0, 6.0
    # bulk phi: solid volume (each sphere cut exactly by the band's planes) in the band from
    # 1 d_s above the base surface to 2 d_s below the layer's top, over the band's volume. A
    # gently poured frictional (mu = 0.5) packing lies between random loose packing (~0.55 for
    # mu >= 0.5) and random close packing (0.64; a 1.5:1 bidisperse mixture packs slightly
    # denser, ~0.65); the free surface and the base are left out of the band: 0.54-0.65
    r = d / 2
    lo, hi = 1.0, (y + r).max() - 2.0
    u0, u1 = np.clip(lo - y, -r, r), np.clip(hi - y, -r, r)
    inside = np.pi * ((r ** 2 * u1 - u1 ** 3 / 3) - (r ** 2 * u0 - u0 ** 3 / 3))
    phi = inside.sum() / (lx * lz * (hi - lo))
    print(f"bulk phi {phi:.4f}, band {lo:.2f}-{hi:.2f}, layer top {(y + r).max():.2f}")
    assert 0.54 < phi < 0.65
    # snb stays layered: the small spheres' centre of mass well below the large ones', and the
    # bottom third almost all small, the top third almost all large (by volume)
    vol = sphere_volume(d)
    small = d < 1.2
    ycom_s, ycom_l = np.average(y[small], weights=vol[small]), np.average(y[~small], weights=vol[~small])
    third = y.max() / 3
    f_small_bottom = vol[small & (y < third)].sum() / vol[y < third].sum()
    f_large_top = vol[~small & (y > 2 * third)].sum() / vol[y > 2 * third].sum()
    print(f"y_com S {ycom_s:.2f}, L {ycom_l:.2f}; f_S bottom third {f_small_bottom:.3f}, f_L top third {f_large_top:.3f}")
    assert ycom_l - ycom_s > 0.3 * y.max()
    assert f_small_bottom > 0.9 and f_large_top > 0.9


def test_two_angles_start_from_one_shared_bed(settled_bed, tmp_path):
    sc, beddir, _ = settled_bed
    starts = []
    for theta in (22, 26):
        scv = tiny_bed_scene(theta=theta)
        run_dir = tmp_path / f"th{theta}"
        write_deck(plan_deck(scv, 1), run_dir, bed=beddir)
        assert "read_restart" in (run_dir / "in.chute").read_text()
        result = li.run_deck(run_dir, ranks=1)
        assert result.complete and li.read_meta(run_dir)["settle"]["settled"]
        step0 = read_frame(dump_files(run_dir)[0][1])
        starts.append(np.column_stack([step0["x"], step0["y"], step0["z"]]))
    bed = read_frame(beddir / BED_DUMP)
    np.testing.assert_allclose(starts[0], starts[1], atol=1e-9)
    np.testing.assert_allclose(starts[0], np.column_stack([bed["x"], bed["y"], bed["z"]]), atol=1e-6)


def test_a_layer_that_cannot_settle_stops_before_the_tilt_with_the_reason(tmp_path):
    # a threshold no packing reaches: the layer is never settled within its cap
    sc = tiny_bed_scene(ke_per_particle=1e-30, max_time=12)
    li.build_deck(sc, 1, tmp_path)
    with pytest.raises(li.LammpsError, match="did not settle before the tilt") as err:
        li.run_deck(tmp_path, ranks=1)
    assert "tmp" in str(err.value) or tmp_path.name in str(err.value)
    assert err.value.returncode == 3
    meta = li.read_meta(tmp_path)
    assert meta["complete"] is False and "did not settle" in meta["error"]
    assert not (tmp_path / "restart" / "chute.0.restart").exists()   # never tilted
    assert read_setup(tmp_path)["settled"] == 0
