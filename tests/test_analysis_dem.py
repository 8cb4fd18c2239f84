"""DEM run directory -> tables: times, base left out, exact observables, windows, seeds, spanwise, CLI."""

import json

import numpy as np
import pandas as pd
import pytest

from analysis.dem import tables as dem
from analysis.__main__ import main
from scene.dump import DumpError
from analysis.dem.spanwise import SpanwiseSpec, zvar
from analysis.dem.synthetic import deck_fields, simple_cubic, write_run
from scene import load_scene

SPECIES = [{"name": "L", "d": 1.0, "type": 1}, {"name": "S", "d": 1.0, "type": 2}]
LX, LZ, DEPTH, BASE_Y = 6.0, 6.0, 8.0, 1.0
DT, TILT = 0.01, 500


def lattice_atoms(t, split="y", v0=0.0):
    """Unit spheres on a simple cubic lattice above a frozen base; L below y = 4 (or z < 3)."""
    c = simple_cubic(LX, DEPTH, LZ, y0=BASE_Y)
    base = simple_cubic(LX, 1.0, LZ, y0=0.0)
    key = c[:, 1] - BASE_Y if split == "y" else c[:, 2]
    typ = np.where(key < (4.0 if split == "y" else 3.0), 1, 2)
    n, nb = len(c), len(base)
    y = c[:, 1] - BASE_Y
    return {"type": np.concatenate([typ, np.full(nb, 3)]), "radius": np.full(n + nb, 0.5),
            "x": np.concatenate([c[:, 0], base[:, 0]]), "y": np.concatenate([c[:, 1], base[:, 1]]),
            "z": np.concatenate([c[:, 2], base[:, 2]]),
            "vx": np.concatenate([v0 + 0.1 * t + 0.2 * y, np.zeros(nb)])}


def make_run(path, seed=1, v0=0.0, split="y", gz=True, scene=None):
    box = np.array([[0, LX], [0, 20.0], [0, LZ]])
    steps = [0] + [TILT + 1000 * k for k in range(11)]           # a settling frame before the tilt
    frames = [(s, lattice_atoms(max(0, (s - TILT) * DT), split, v0)) for s in steps]
    return write_run(path, SPECIES, frames, box, base_type=3, base_surface_y=BASE_Y, dt=DT, tilt_step=TILT,
                     seed=seed, gz=gz, scene=scene)


def test_run_tables(tmp_path):
    make_run(tmp_path / "run")
    settings = dem.Settings(bin_width=0.5, window=20.0, profile_times=(0.0, 50.0, 100.0))
    run, ts, prof = dem.analyse_run(tmp_path / "run", settings)
    np.testing.assert_allclose(ts["t"], np.arange(11) * 10.0)         # pre-tilt frame skipped
    assert list(ts.columns[:6]) == ["t", "h", "v_avg", "phi_avg", "y_com_L", "y_com_S"]
    np.testing.assert_allclose(ts["y_com_L"], 2.0)                    # centres 0.5..3.5 above the base
    np.testing.assert_allclose(ts["y_com_S"], 6.0)
    np.testing.assert_allclose(ts["h"], DEPTH)
    np.testing.assert_allclose(ts["phi_avg"], np.pi / 6, rtol=1e-12)
    np.testing.assert_allclose(ts["solid_depth"], DEPTH * np.pi / 6, rtol=1e-12)   # base left out
    # v = 0.1 t + 0.2 y: mass average 0.1 t + 0.2 * 4
    np.testing.assert_allclose(ts["v_avg"], 0.1 * ts["t"] + 0.8, rtol=1e-12)
    assert sorted(prof["t"].unique()) == [0.0, 50.0, 100.0]
    p50 = prof[prof["t"] == 50.0]
    np.testing.assert_allclose(p50["phi"], np.pi / 6, rtol=1e-12)
    assert (p50["n_frames"] == 3).all()                                # t = 40, 50, 60
    np.testing.assert_allclose(p50["f_L"], np.where(p50["y"] < 4, 1.0, 0.0), atol=1e-14)
    # window average of 0.1 t is 0.1 * 50; bins see centres at the lattice plane, y_c = k + 0.5
    np.testing.assert_allclose(p50["v"], 5.0 + 0.2 * (np.floor(p50["y"]) + 0.5), rtol=1e-12)
    p0 = prof[prof["t"] == 0.0]
    assert (p0["n_frames"] == 1).all()                                 # the window shrinks at the start
    assert len(p50) == DEPTH / 0.5


def test_window_frames():
    times = np.arange(0, 101, 10.0)
    assert list(dem.window_frames(times, 50, 20)) == [4, 5, 6]
    assert list(dem.window_frames(times, 0, 20)) == [0]
    assert list(dem.window_frames(times, 100, 40)) == [10]
    assert list(dem.window_frames(times, 95, 40)) == [9, 10]
    assert dem.window_frames(times, 150, 20).size == 0


def test_seeds_give_mean_and_spread(tmp_path):
    runs = [make_run(tmp_path / f"s{k}", seed=k, v0=v0) for k, v0 in ((1, 0.0), (2, 1.0))]
    settings = dem.Settings(bin_width=0.5, window=20.0, profile_times=(50.0,))
    dem.analyse_runs(runs, settings, tmp_path / "out")
    ts = pd.read_csv(tmp_path / "out" / "timeseries.csv")
    np.testing.assert_allclose(ts["v_avg"], 0.1 * ts["t"] + 1.3, rtol=1e-12)
    np.testing.assert_allclose(ts["v_avg_sd"], np.sqrt(0.5), rtol=1e-12)
    np.testing.assert_allclose(ts["y_com_L_sd"], 0.0, atol=1e-12)
    assert (ts["n_seeds"] == 2).all()
    prof = pd.read_csv(tmp_path / "out" / "profiles.csv")
    assert "f_L_sd" in prof and "v_sd" in prof
    for k, v0 in ((1, 0.0), (2, 1.0)):                                # each seed's own table
        seed = pd.read_csv(tmp_path / "out" / "seeds" / str(k) / "timeseries.csv")
        np.testing.assert_allclose(seed["v_avg"], 0.1 * seed["t"] + 0.8 + v0, rtol=1e-12)
    meta = json.loads((tmp_path / "out" / "dem_analysis.json").read_text())
    assert meta["seeds"] == [1, 2] and meta["frames"] == 11 and meta["base_area"] == LX * LZ   # from dem.json and the dumps


def test_kinematic_flow_table_is_every_frame_s_window_mean_over_seeds(tmp_path):
    """flow.csv, what the model driven by the DEM's flow reads: each frame's window-averaged
    phi and v per bin, the layer height, the seed mean (known answers of the lattice runs)."""
    runs = [make_run(tmp_path / f"s{k}", seed=k, v0=v0) for k, v0 in ((1, 0.0), (2, 1.0))]
    dem.analyse_runs(runs, dem.Settings(bin_width=0.5, window=20.0, profile_times=(50.0,)), tmp_path / "out")
    flow = pd.read_csv(tmp_path / "out" / "flow.csv")
    assert list(flow.columns) == [*dem.FLOW_COLUMNS, "n_seeds"] and (flow["n_seeds"] == 2).all()
    np.testing.assert_allclose(sorted(flow["t"].unique()), np.arange(11) * 10.0)   # every frame after the tilt
    np.testing.assert_allclose(flow["h"], DEPTH)
    np.testing.assert_allclose(flow["phi"], np.pi / 6, rtol=1e-12)
    # the window (20) around an inner frame holds it and its two neighbours: their mean is its own
    # time's 0.1 t; the seeds' v0 average to 0.5; bins see the lattice plane's 0.2 (floor(y) + 0.5)
    inner = flow[(flow["t"] > 0) & (flow["t"] < 100)]
    np.testing.assert_allclose(inner["v"], 0.1 * inner["t"] + 0.5 + 0.2 * (np.floor(inner["y"]) + 0.5), rtol=1e-12)
    assert len(flow) == 11 * DEPTH / 0.5


def test_spanwise_bands(tmp_path):
    make_run(tmp_path / "run", split="z", gz=False)
    settings = dem.Settings(profile_times=(0.0, 50.0), spanwise=SpanwiseSpec(n_slices=2, map_dz=1.0, map_dy=1.0))
    run, ts, _ = dem.analyse_run(tmp_path / "run", settings)
    # L fills z < 3, S z > 3: every cell is pure, every row half and half
    np.testing.assert_allclose(ts["zvar_L"], 0.5, rtol=1e-12)
    np.testing.assert_allclose(ts["zvar"], 0.5, rtol=1e-12)
    run.span.write(tmp_path, (50.0,), 20.0, run.species)
    slices = pd.read_csv(tmp_path / "spanwise_profiles.csv")
    assert sorted(slices["z"].unique()) == [1.5, 4.5]
    np.testing.assert_allclose(slices[slices["z"] == 1.5]["f_L"], 1.0)
    np.testing.assert_allclose(slices["phi"], np.pi / 6, rtol=1e-12)
    grid = pd.read_csv(tmp_path / "spanwise_map.csv")
    assert len(grid["z"].unique()) == 6


def test_zvar_of_a_uniform_state_is_zero():
    vol = np.ones((3, 4, 5))
    np.testing.assert_allclose(zvar(vol), 0.0)


def test_unknown_type_and_missing_dumps(tmp_path):
    run = make_run(tmp_path / "run")
    meta = json.loads((run / "dem.json").read_text())
    species = meta["species"]
    meta["species"] = species[:1]
    (run / "dem.json").write_text(json.dumps(meta))
    with pytest.raises(dem.RunError, match=r"atom types \[2\] are neither"):
        dem.bin_run(run, 0.5)
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "dem.json").write_text(json.dumps({**meta, "species": species}))
    (tmp_path / "empty" / "finished.txt").write_text((run / "finished.txt").read_text())
    with pytest.raises(dem.RunError, match="no dump files"):
        dem.bin_run(tmp_path / "empty", 0.5)


SCENE = """
name: mini
species:
  - {name: L, d: 1.0, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 25
depth: 8
t_end: 100
output: {profile_times: [0, 50, 100]}
dem:
  small: {base: [6, 6], depth: 8, t_end: 100}
  sampling: {bin_width: 0.5, average_window: 20}
"""


def test_cli_dem_with_scene(tmp_path, capsys):
    (tmp_path / "scene.yaml").write_text(SCENE)
    make_run(tmp_path / "run", scene=deck_fields(load_scene(tmp_path / "scene.yaml").at_variant("small")))
    code = main(["dem", str(tmp_path / "run"), "--scene", str(tmp_path / "scene.yaml"), "--variant", "small",
                 "-o", str(tmp_path / "out")])
    assert code == 0
    prof = pd.read_csv(tmp_path / "out" / "profiles.csv")
    assert sorted(prof["t"].unique()) == [0.0, 50.0, 100.0]
    grid = pd.read_csv(tmp_path / "out" / "spanwise_map.csv")          # L below y = 4 in every column
    assert sorted(grid["t"].unique()) == [0.0, 50.0, 100.0]
    filled = grid[grid["phi"] > 0]
    np.testing.assert_allclose(filled["f_L"], np.where(filled["y"] < 4, 1.0, 0.0), atol=1e-12)
    # a truncated dump fails with one line naming the file and frame
    dump = sorted((tmp_path / "run" / "dump").glob("flow.*"))[3]
    dump.write_bytes(dump.read_bytes()[:-200])
    assert main(["dem", str(tmp_path / "run"), "-o", str(tmp_path / "out2")]) == 2
    err = capsys.readouterr().err
    assert str(dump) in err and "frame 0" in err


def test_dem_state_profiles_at_the_seed_mean_s_well_mixed_point(tmp_path):
    """``dem.restart_model_at: well_mixed``: the binning profiles the DEM at its own well-mixed
    point too, so that the restart (rule restart_scene) takes the state there. The L layer (below
    y = 4 at first) moves up through the periodic lattice at ``rate`` d per time unit, so L and S
    have one y_com (4) when it has moved by 1.5-2.5 lattice planes: at t = 20 at rate 0.1 (the
    first such frame), at the last frame only at rate 0.016. That run ends before it is mixed: it
    is binned as asked, and the restart is left to refuse it."""
    def mixing_run(path, rate):
        def atoms(t):
            a = lattice_atoms(t)
            flowing = a["type"] != 3
            key = np.mod(a["y"][flowing] - BASE_Y - rate * t, DEPTH)
            a["type"][flowing] = np.where(key < 4.0, 1, 2)
            return a
        steps = [0] + [TILT + 1000 * k for k in range(11)]
        frames = [(s, atoms(max(0, (s - TILT) * DT))) for s in steps]
        return write_run(path, SPECIES, frames, np.array([[0, LX], [0, 20.0], [0, LZ]]), base_type=3,
                         base_surface_y=BASE_Y, dt=DT, tilt_step=TILT, seed=1)

    settings = dem.Settings(bin_width=0.5, window=5.0, profile_times=(0.0, 100.0), well_mixed_profile=True)
    meta = dem.analyse_runs([mixing_run(tmp_path / "mixes", 0.1)], settings, tmp_path / "out")
    ts = pd.read_csv(tmp_path / "out" / "timeseries.csv").set_index("t")
    assert ts.loc[20.0, "y_com_L"] == pytest.approx(4.0) == ts.loc[20.0, "y_com_S"]
    assert ts.loc[10.0, "y_com_S"] - ts.loc[10.0, "y_com_L"] == pytest.approx(2.0)
    assert meta["well_mixed_time"] == 20.0
    prof = pd.read_csv(tmp_path / "out" / "profiles.csv")
    assert sorted(prof["t"].unique()) == [0.0, 20.0, 100.0]
    # the state there (window 5: that frame alone): L in 2 <= y < 6 above the base
    p20 = prof[prof["t"] == 20.0]
    np.testing.assert_allclose(p20["f_L"], np.where((p20["y"] > 2) & (p20["y"] < 6), 1.0, 0.0), atol=1e-14)
    meta = dem.analyse_runs([mixing_run(tmp_path / "slow", 0.016)], settings, tmp_path / "out_slow")
    assert meta["well_mixed_time"] is None          # closest at the last frame, t = 100
    assert sorted(pd.read_csv(tmp_path / "out_slow" / "profiles.csv")["t"].unique()) == [0.0, 100.0]
