"""A tiny real LAMMPS run with per-atom stress output: the binned stress holds up the layer."""

import io
import math

import numpy as np
import pytest

import lammps_inputs as li
import scene
from analysis.calibration.bulk import bulk_state
from analysis.calibration.stress import stress_frames
from scene.dump import STRESS_COLUMNS

pytestmark = pytest.mark.lammps


def test_static_layer_stress_is_its_weight(tmp_path):
    """theta = 5 deg (below mu_s: the layer stays at rest): sigma_yy(y) = g cos(theta) int_y^h phi,
    tau = tan(theta) sigma_yy, P > 0, from the contact stress of ~280 spheres."""
    theta = 5.0
    sc = scene.load_scene({
        "name": "hydro", "theta": theta, "depth": 6, "t_end": 3,
        "species": [{"name": "S", "d": 1.0, "fraction": 1.0}],
        "dem": {"small": {"base": [6, 6], "depth": 6, "t_end": 3, "start_shear": 0.0},   # at rest
                "sampling": {"dump_interval": 0.5, "restart_interval": 1.5, "thermo_interval": 0.5, "stress": True},
                "settle": {"max_time": 40}}}).at_variant("small")
    info = li.build_deck(sc, 1, tmp_path)
    assert "compute         satom all stress/atom NULL virial" in (tmp_path / "in.flow").read_text()
    assert info.meta["dump"]["columns"][-4:] == list(STRESS_COLUMNS)
    li.run_deck(tmp_path, ranks=1, out=io.StringIO())
    bins, frames = stress_frames(tmp_path, 1.0, t_min=1.0)
    assert len(frames) == 5
    state = bulk_state(frames, bins.centres, 1.0, [1.0])
    th = math.radians(theta)
    w = bins.width
    # overburden above each bin centre: the bins above, and half the bin itself
    overburden = np.cumsum(state.phi[::-1])[::-1] * w - 0.5 * state.phi * w
    b = state.bulk
    assert b.sum() >= 2
    assert np.all(state.pressure[b] > 0)
    weight = math.cos(th) * overburden[b]
    assert state.sigma_yy[b].sum() == pytest.approx(weight.sum(), rel=0.08)
    assert state.tau[b].sum() == pytest.approx(math.tan(th) * state.sigma_yy[b].sum(), rel=0.15)
    # the whole layer: the stress on the lowest bin's centre carries nearly all the weight
    assert state.sigma_yy[0] == pytest.approx(math.cos(th) * overburden[0], rel=0.15)
    assert np.all(np.abs(np.nan_to_num(state.v[b])) < 0.05)              # at rest
