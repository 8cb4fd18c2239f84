"""Shared fixtures. Keep each group together, under a header naming what it is for."""

import numpy as np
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
  sampling: {dump_interval: 10, bin_width: 0.5, average_window: 10}
"""
#: synthetic runs: time step, dump interval (steps), frames (tilt at step 0)
RUN_DT, RUN_EVERY, RUN_FRAMES = 0.01, 1000, 5


def _run_atoms(t):
    """Unit spheres on a 4 x 4 x 4 cubic lattice (L below y = 2, S above) on a frozen base monolayer."""
    from analysis.synthetic import simple_cubic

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
    from analysis.synthetic import deck_fields, write_run
    from scene import load_scene

    fields = deck_fields(load_scene(run_scene_file).at_variant("small"))

    def make(path, seed=1, gz=True, **changes):
        frames = [(k * RUN_EVERY, _run_atoms(k * RUN_EVERY * RUN_DT)) for k in range(RUN_FRAMES)]
        species = [{"name": "L", "d": 1.0, "type": 1}, {"name": "S", "d": 1.0, "type": 2}]
        box = np.array([[0, 4.0], [0, 12.0], [0, 4.0]])
        return write_run(path, species, frames, box, base_type=3, base_surface_y=1.0, dt=RUN_DT, seed=seed,
                         gz=gz, scene={**fields, **changes})

    return make
