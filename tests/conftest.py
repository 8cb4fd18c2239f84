"""Shared fixtures. Keep each group together, under a header naming what it is for."""

import types

import numpy as np
import pandas as pd
import pytest


# ----------------------------------------------------------------------------------------
# DEM run directories (analysis): a tiny complete synthetic run and the scene it belongs to
# ----------------------------------------------------------------------------------------
RUN_SCENE = """
name: tiny-run
species:
  - {name: L, d: 1.0, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 25
depth: 4
t_end: 40
output: {profile_times: [0, 20, 40]}
dem:
  small: {base: [4, 4], depth: 4, t_end: 40}
  sampling: {dump_interval: 10, restart_interval: 20, thermo_interval: 10, bin_width: 0.5, average_window: 10}
"""
#: synthetic runs: time step, dump interval (steps), frames (tilt at step 0)
RUN_DT, RUN_EVERY, RUN_FRAMES = 0.01, 1000, 5


def _run_atoms(t):
    """Unit spheres on a 4 x 4 x 4 cubic lattice (L below y = 2, S above) on a frozen base monolayer."""
    from analysis.dem.synthetic import simple_cubic

    flow, base = simple_cubic(4, 4, 4, y0=1.0), simple_cubic(4, 1, 4)
    typ = np.where(flow[:, 1] < 3.0, 1, 2)
    xyz = np.vstack([flow, base])
    return {"type": np.concatenate([typ, np.full(len(base), 3)]), "radius": np.full(len(xyz), 0.5),
            "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2],
            "vx": np.concatenate([0.1 * t + 0.2 * (flow[:, 1] - 1.0), np.zeros(len(base))])}


@pytest.fixture
def run_scene_file(tmp_path):
    """The scene file of :func:`make_dem_run`'s runs (analysed at its small variant)."""
    path = tmp_path / "tiny-run.yaml"
    path.write_text(RUN_SCENE)
    return path


@pytest.fixture
def make_dem_run(run_scene_file):
    """Factory ``make_dem_run(path, seed=1, gz=True, **dem_json_changes) -> run_dir``: a complete
    synthetic run of the tiny-run scene, 5 frames from the tilt (t = 0, 10, ..., 40), 64
    flowing spheres and 16 base spheres; ``dem_json_changes`` overwrite dem.json fields."""
    from analysis.dem.synthetic import deck_fields, write_run
    from scene import load_scene

    fields = deck_fields(load_scene(run_scene_file).at_variant("small"))

    def make(path, seed=1, gz=True, **changes):
        frames = [(k * RUN_EVERY, _run_atoms(k * RUN_EVERY * RUN_DT)) for k in range(RUN_FRAMES)]
        species = [{"name": "L", "d": 1.0, "type": 1}, {"name": "S", "d": 1.0, "type": 2}]
        box = np.array([[0, 4.0], [0, 12.0], [0, 4.0]])
        return write_run(path, species, frames, box, base_type=3, base_surface_y=1.0, dt=RUN_DT, seed=seed,
                         gz=gz, scene={**fields, **changes})

    return make


# ----------------------------------------------------------------------------------------
# model and DEM tables with known differences (analysis compare, figures)
# ----------------------------------------------------------------------------------------
# (defined here, used through the fixture below)
def _model_tables(h=10.0):
    # non-uniform cells as a finite-volume model writes them, profiles at t = 0 and 100
    edges = h * (1 - np.cos(np.linspace(0, np.pi / 2, 31)))
    y = 0.5 * (edges[1:] + edges[:-1])
    prof = []
    for t in (0.0, 100.0):
        fl = 0.5 + (t / 100.0) * 0.04 * (y - 5.0)
        prof.append(pd.DataFrame({"t": t, "y": y, "phi": 0.58, "v": 0.1 * y, "f_L": fl, "f_S": 1 - fl}))
    t = np.linspace(0, 100, 101)
    ts = pd.DataFrame({"t": t, "h": h, "v_avg": 2.2, "phi_avg": 0.58, "y_com_L": 5 + 0.01 * t,
                       "y_com_S": 5 - 0.01 * t})
    return ts, pd.concat(prof, ignore_index=True)


def _dem_tables(h=10.0, df=0.1, dy=0.2, sd=False):
    y = (np.arange(24) + 0.5) * 0.5
    prof = []
    for t in (0.0, 50.0, 100.0):
        fl = 0.5 + (t / 100.0) * 0.04 * (y - 5.0) + df
        inside = y < h
        prof.append(pd.DataFrame({"t": t, "y": y, "phi": np.where(inside, 0.58, 0.0), "v": 0.1 * y,
                                  "f_L": np.where(inside, fl, np.nan), "f_S": np.where(inside, 1 - fl, np.nan)}))
    t = np.arange(0, 101, 10.0)
    ts = pd.DataFrame({"t": t, "h": h, "v_avg": 2.0, "phi_avg": 0.58, "y_com_L": 5 + 0.01 * t + dy,
                       "y_com_S": 5 - 0.01 * t - dy})
    if sd:
        ts["y_com_L_sd"] = 0.05
        ts["y_com_S_sd"] = 0.05
        ts["v_avg_sd"] = 0.1
        ts["n_seeds"] = 3
    return ts, pd.concat(prof, ignore_index=True)


def _write_tables(d, ts, prof):
    d.mkdir(parents=True, exist_ok=True)
    ts.to_csv(d / "timeseries.csv", index=False)
    prof.to_csv(d / "profiles.csv", index=False)
    return d


@pytest.fixture
def tables():
    """``tables.model(h)``, ``tables.dem(h, df, dy, sd)``: (timeseries, profiles) of a model and a
    DEM layer of species L, S whose f_L differ by ``df`` and y_com by ``dy``;
    ``tables.write(dir, ts, prof)`` writes them as an output directory."""
    return types.SimpleNamespace(model=_model_tables, dem=_dem_tables, write=_write_tables)


# ----------------------------------------------------------------------------------------
# a real tiny LAMMPS chute, run once per session (deck generator command line, --run)
# ----------------------------------------------------------------------------------------
#: a 6 x 6 base, 5 deep ternary chute (~120 flowing spheres + ~35 base) at 30 degrees, from
#: rest, to t = 2 with frames every 0.5 (tests/test_lammps_runs.py tells why 30 degrees)
TINY_CHUTE = {"name": "tiny", "theta": 30, "depth": 5, "t_end": 2.0,
              "species": [{"name": "L", "d": 1.5, "fraction": 1 / 3}, {"name": "M", "d": 1.25, "fraction": 1 / 3},
                          {"name": "S", "d": 1.0, "fraction": 1 / 3}],
              "dem": {"small": {"base": [6, 6], "depth": 5, "t_end": 2.0, "start_shear": 0.0},
                      "sampling": {"dump_interval": 0.5, "restart_interval": 0.5, "thermo_interval": 0.1},
                      "settle": {"max_time": 40}}}


@pytest.fixture(scope="session")
def tiny_lammps_run(tmp_path_factory):
    """``scene_file``, ``run`` (its directory) and ``scene`` (at the small variant) of a real
    LAMMPS run of :data:`TINY_CHUTE`, seed 1, made once per session by ``python -m
    lammps_inputs SCENE --run`` (in-process). Tests that change it work on a copy."""
    import yaml

    import scene
    from lammps_inputs.cli import main as lammps_main

    work = tmp_path_factory.mktemp("tiny-lammps")
    scene_file = work / "tiny.yaml"
    scene_file.write_text(yaml.safe_dump(TINY_CHUTE, sort_keys=False))
    run = work / "run"
    assert lammps_main([str(scene_file), "--variant", "small", "--seed", "1", "-o", str(run), "--run"]) == 0
    return types.SimpleNamespace(scene_file=scene_file, run=run,
                                 scene=scene.load_scene(scene_file).at_variant("small"))
