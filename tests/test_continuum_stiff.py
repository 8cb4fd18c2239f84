"""The stiff and extreme model suite (config/suites/model-stiff.yaml): each case ends with its
expected result (conservation to round-off, every f_i in [0, 1] within the integrator's
tolerance, known limits) or with a clear message before integrating.

The suite runs here on a coarse grid and to a short t_end; the accuracy target runs the same
cases at their own grid and t_end for the report.
"""

from pathlib import Path

import numpy as np
import pytest

from continuum import closures, run
from continuum import solver as solver_module
from continuum.studies import run_case
from scene import SceneError, load_scene, read_scene_file

ROOT = Path(__file__).resolve().parents[1]
SUITE = ROOT / "config" / "suites" / "model-stiff.yaml"
QUICK = {"t_end": 400, "model": {"numerics": {"cells": 40}}}
#: the integrator may move f past 0 or 1 by a few times its absolute tolerance (1e-8)
BOUND = 1e-7


def suite(**overrides):
    return {sc.name.removeprefix("stiff-"): sc for sc in read_scene_file(SUITE, overrides={**QUICK, **overrides})}


CASES = suite()
FINISHING = [k for k in CASES if not k.endswith("-outside")]


@pytest.fixture(scope="module")
def outcomes():
    return {k: run_case(sc) for k, sc in CASES.items()}


@pytest.mark.parametrize("case", FINISHING)
def test_case_finishes_conserving_and_bounded(outcomes, case):
    out = outcomes[case]
    assert out["outcome"] == "finished", out["message"]
    assert out["t_reached"] == pytest.approx(CASES[case].t_end)
    assert out["sum_f_error"] < 1e-12 and out["inventory_error"] < 1e-12
    assert min(out["f_min"]) > -BOUND and max(out["f_max"]) < 1 + BOUND
    assert out["steps"] > 0 and out["rhs_evaluations"] >= out["steps"]


FOURTH_ORDER = suite(model={"numerics": {"cells": 40, "face_order": 4}})


@pytest.mark.parametrize("case", FINISHING)
def test_case_finishes_conserving_and_bounded_with_fourth_order_exchanges(case):
    # the blend falls back to SG at large cell Peclet numbers and next to empty cells: the
    # same bounds hold on every stiff and extreme case
    out = run_case(FOURTH_ORDER[case])
    assert out["outcome"] == "finished", out["message"]
    assert out["sum_f_error"] < 1e-12 and out["inventory_error"] < 1e-12
    assert min(out["f_min"]) > -BOUND and max(out["f_max"]) < 1 + BOUND


def rise(sc, out, i):
    """How far species i's centre of mass moved (d_s) from the start, beyond the layer's dilation."""
    start = run(sc, t_eval=[0.0])
    return out["y_com_end"][i] - start.y_com()[0, i] * out["h_end"] / start.h[0]


def test_ratio_5_moves_the_way_its_net_force_points(outcomes):
    # the Yennemadi fit gives alpha0 < 0 at r = 5 (phi (1 + 2.11 e^{-5/4.17}) - 1 = -0.02 at
    # phi = 0.6, lower where the flow dilates): the large species sinks, a prediction of the
    # closure far outside the paper's size ratios, not a numerical artefact
    sc = CASES["ratio5"]
    alpha_L = closures.net_upward_force(np.array([0.5, 0.5]), sc.diameters, 0.58, sc.params)[0]
    assert alpha_L < 0
    assert rise(sc, outcomes["ratio5"], 0) < -0.5


def test_ten_species_with_two_sizes_equals_the_binary():
    # species of equal diameter are one material (docs/model.md point 2): ten species of two sizes
    # are the 2:1 half-half binary to solver tolerance
    tight = {"cells": 40, "rtol": 1e-9, "atol": 1e-12}
    ten = [{"name": f"s{k}", "d": 2.0 if k < 5 else 1.0, "fraction": 0.1} for k in range(10)]
    binary = [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]
    base = {"name": "t", "theta": 25, "depth": 28, "t_end": 400, "model": {"numerics": tight}}
    r10, r2 = run(load_scene({**base, "species": ten})), run(load_scene({**base, "species": binary}))
    np.testing.assert_allclose(r10.f[:, :5].sum(axis=1), r2.f[:, 0], atol=1e-7)
    np.testing.assert_allclose(r10.y_com()[:, 0], r2.y_com()[:, 0], atol=1e-6)


def test_ten_species_largest_rises_most(outcomes):
    out = outcomes["ten-species"]
    y = np.array(out["y_com_end"])
    assert int(np.argmax(y)) == 0 and y[0] > y[-1] + 2.0     # 3 d_s on top, 1 d_s below


def test_trace_species_is_linear_and_leaves_the_host_alone(outcomes):
    # a trace is a linear problem: doubling it doubles its profile, and the host hardly moves
    out = outcomes["trace"]
    sc = CASES["trace"]
    assert rise(sc, out, 0) > 1.0 and abs(rise(sc, out, 1)) < 0.01
    doubled = sc.with_changes(species=[{"name": "L", "d": 2.0, "fraction": 0.002}, {"name": "S", "d": 1.0, "fraction": 0.998}])
    a, b = run(sc, t_eval=[0.0, 400.0]), run(doubled, t_eval=[0.0, 400.0])
    np.testing.assert_allclose(b.f[-1, 0] / 0.002, a.f[-1, 0] / 0.001, rtol=0.01)


def test_near_pure_large_lets_the_small_trace_sink(outcomes):
    out = outcomes["near-pure"]
    assert rise(CASES["near-pure"], out, 1) < -1.0 and min(out["f_min"]) >= 0.0


def test_window_ends_inside_flow_and_outside_are_refused_before_integrating(outcomes, monkeypatch):
    low, high = run(CASES["window-low-inside"]), run(CASES["window-high-inside"])
    assert 0 < low.v_avg()[-1] < 0.2 * high.v_avg()[-1]      # creeping near mu_s, fast near mu_m

    def no_integration(*args, **kwargs):
        raise AssertionError("the system was built: the refusal came too late")

    monkeypatch.setattr(solver_module, "build_system", no_integration)
    for case, words in (("window-low-outside", "below the steady-flow window"),
                        ("window-high-outside", "above the steady-flow window")):
        out = run_case(CASES[case])
        assert out["outcome"] == "refused" and words in out["message"]
        assert "mu_s = 0.342" in out["message"] and "mu_m = 0.557" in out["message"]
        assert outcomes[case]["outcome"] == "refused"


def test_no_diffusion_fronts_are_sharp_and_bounded(outcomes):
    # on the grid this was measured on: a front at the grid scale is as sharp as the cells where
    # it sits (the default refinement 2 has larger cells near the surface than 4)
    sc = CASES["no-diffusion"]
    sc = sc.with_changes(model={**sc.model, "numerics": {**sc.model["numerics"], "surface_refinement": 4.0}})
    sharp = run(sc)
    smooth = run(sc.with_changes(model={**sc.model, "b": 0.041}))
    assert sharp.f.min() > -BOUND and sharp.f.max() < 1 + BOUND
    steepest = [np.max(np.abs(np.diff(r.f[-1, 0]) / np.diff(r.xi))) for r in (sharp, smooth)]
    assert steepest[0] > 2 * steepest[1]


def test_diffusion_exactly_zero_is_refused_naming_the_field():
    data = {"name": "t", "species": [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
            "theta": 25, "depth": 28, "t_end": 100, "model": {"b": 0.0}}
    with pytest.raises(SceneError, match="must be positive") as err:
        load_scene(data)
    assert err.value.field == "model.b"


@pytest.mark.parametrize("field, change, message", [
    ("depth", {"depth": 0}, "positive"),
    ("species[0].fraction", {"species": [{"name": "L", "d": 2.0, "fraction": 1.001}, {"name": "S", "d": 1.0, "fraction": -0.001}]}, "in \\[0, 1\\]"),
    ("model.numerics.cells", {"model": {"numerics": {"cells": 4}}}, "at least 8"),
])
def test_extreme_inputs_refused_naming_the_field(field, change, message):
    data = {"name": "t", "species": [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
            "theta": 25, "depth": 28, "t_end": 100, **change}
    with pytest.raises(SceneError, match=message) as err:
        load_scene(data)
    assert err.value.field == field


def test_thin_and_thick_layers_dilate_and_segregate(outcomes):
    for case, depth in (("thin", 5.0), ("thick", 200.0)):
        out = outcomes[case]
        assert depth < out["h_end"] < depth * 1.2
        assert out["y_com_end"][0] > out["y_com_end"][2]
    assert rise(CASES["thin"], outcomes["thin"], 0) > 0.3


def test_large_near_base_start_rises_through_the_sharp_interface(outcomes):
    sc = CASES["lnb"]
    out = outcomes["lnb"]
    y0 = run(sc, t_eval=[0.0]).y_com()[0]
    assert y0[0] < y0[1] < y0[2]                               # L | M | S from the base up
    # slow at first (the paper: the 1D model misses t < 1000 of the DEM's LNB run), but upwards
    # f >= 0 to round-off (Newton's corrections carry ~1e-19 where a species is absent)
    assert rise(sc, out, 0) > 0.5 and min(out["f_min"]) > -1e-15
