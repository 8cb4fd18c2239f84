"""The accuracy study's pieces: conservative projection, work-precision with its observed
order, and the DEM-difference table (on tables the model writes in the DEM's layout)."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from analysis.accuracy.study import dem_scale_differences, dem_suite_row
from continuum import run, write_outputs
from continuum.grid import stretched_grid
from continuum.studies import observed_order, project_cells, work_precision, work_precision_front
from scene import load_scene

TERN = [{"name": "L", "d": 2.0, "fraction": 1 / 3}, {"name": "M", "d": 1.5, "fraction": 1 / 3},
        {"name": "S", "d": 1.0, "fraction": 1 / 3}]


def tern(**changes):
    data = {"name": "wp", "species": TERN, "theta": 25, "depth": 20, "t_end": 300,
            "output": {"profile_times": [0, 150, 300], "timeseries_dt": 10}, "model": {"numerics": {"cells": 24, "rtol": 1e-5, "atol": 1e-8}}}
    return load_scene({**data, **changes})


def test_projection_is_exact_cell_averaging():
    fine, coarse = stretched_grid(96, 4.0), stretched_grid(20, 3.0)
    x = fine.centres
    values = np.stack([np.sin(3 * x) ** 2, 1 - np.sin(3 * x) ** 2])
    on = project_cells(values, fine.faces, coarse.faces)
    # integrals over [0, 1] and every partition of unity are kept exactly
    np.testing.assert_allclose(on @ coarse.widths, values @ fine.widths, rtol=1e-13)
    np.testing.assert_allclose(on.sum(axis=0), 1.0, atol=1e-13)
    # a coarse grid whose faces are fine faces gets the plain width-weighted means
    sub = fine.faces[::4]
    direct = np.add.reduceat(values * fine.widths, np.arange(0, 96, 4), axis=1) / np.diff(sub)
    np.testing.assert_allclose(project_cells(values, fine.faces, sub), direct, rtol=1e-12)


def test_observed_order_of_exact_power_laws():
    n = np.array([10, 20, 40, 80])
    assert observed_order(n, 3.0 * n ** -2.0) == pytest.approx(2.0)
    assert observed_order(n, [1e-3, np.nan, 0.0, 1e-4]) == pytest.approx(math.log(10) / math.log(8))
    assert math.isnan(observed_order(n, [1e-3, np.nan, np.nan, np.nan]))


def test_work_precision_shows_second_order_in_space_and_marks_the_default():
    wp = work_precision(tern(), cells=(12, 24, 48), rtols=(1e-4, 1e-7), reference_cells=192)
    t = wp.table
    # the scene's default (24 cells, rtol 1e-5) joins the grids and tolerances asked for
    assert len(t) == 9 and t["is_default"].sum() == 1
    default = t[t["is_default"]].iloc[0]
    assert default["cells"] == 24 and default["rtol"] == pytest.approx(1e-5)
    tight = t[np.isclose(t["rtol"], 1e-7)].sort_values("cells")
    assert np.all(np.diff(tight["err_ycom"]) < 0) and np.all(np.diff(tight["err_f"]) < 0)
    assert 1.6 < wp.order_space["err_ycom"] < 2.6 and 1.4 < wp.order_space["err_f"] < 2.6
    # the time error alone follows the tolerance and sits far below the space error
    loose = t[(t["cells"] == 48) & np.isclose(t["rtol"], 1e-4)].iloc[0]
    assert 0 < loose["err_ycom_time"] < loose["err_ycom"]
    assert (t["sum_f_error"] < 1e-12).all() and (t["wall_time_s"] > 0).all()
    assert t["on_front"].any() and t["on_front"].dtype == bool
    json.dumps(wp.to_dict())                     # the facts the report caption reads


def test_work_precision_front_keeps_the_undominated_runs():
    table = pd.DataFrame({"wall_time_s": [1.0, 2.0, 3.0, 2.5, 4.0, np.nan],
                          "err_ycom": [1e-2, 1e-3, 1e-4, 2e-3, 1e-4, 1e-9]})
    # 2.5 s / 2e-3 is beaten by 2 s / 1e-3; 4 s / 1e-4 by 3 s / 1e-4; a failed run (NaN) is off the front
    assert work_precision_front(table).tolist() == [True, True, True, False, False, False]


def fake_run(path, seed, box, steps, wall):
    path.write_text(json.dumps({"n_atoms": {"flowing": 1234, "base": 100}, "box": box, "dt": 1e-4, "end_step": steps,
                                "wall_time_s_this_attempt": wall, "ranks": 1, "complete": True, "seed": seed}))
    return path


def test_dem_differences_of_two_model_resolutions(tmp_path):
    # tables of the DEM layout (the model writes the same columns): a coarse run against a fine one
    fine, coarse = tern(model={"numerics": {"cells": 48}}), tern(t_end=200, output={"profile_times": [0, 150], "timeseries_dt": 10},
                                                                  model={"numerics": {"cells": 12}})
    ref_dir, other_dir = tmp_path / "ref", tmp_path / "other"
    write_outputs(run(fine), fine, ref_dir)
    write_outputs(run(coarse), coarse, other_dir)
    runs = [fake_run(tmp_path / "ref.json", 1, [10, 16, 10], 3_000_000, 120.0)]
    table = dem_scale_differences((ref_dir, runs), {"coarse": (other_dir, [fake_run(tmp_path / "o.json", 2, [20, 16, 20], 2_000_000, 300.0)])},
                                  tmp_path / "out")
    assert table["label"].tolist() == ["small (reference)", "coarse"]
    row = table.iloc[1]
    assert row["t_compared"] == 200 and row["dem_wall_time_s"] == 300.0 and row["atoms"] == 1234
    direct = np.abs(pd.read_csv(other_dir / "timeseries.csv").set_index("t")["y_com_L"]
                    - pd.read_csv(ref_dir / "timeseries.csv").set_index("t")["y_com_L"]).dropna()
    assert row["ycom_max_L"] == pytest.approx(direct.max(), rel=1e-6) and row["ycom_max_L"] > 0
    assert np.isfinite(row["rms_f_L"])
    written = pd.read_csv(tmp_path / "out" / "coarse" / "summary.csv").iloc[0]       # the comparison it ran
    assert written["ycom_max_L"] == pytest.approx(row["ycom_max_L"]) and written["rms_f_L"] == pytest.approx(row["rms_f_L"])


def test_dem_suite_row_reports_failure_and_bounds(tmp_path):
    assert dem_suite_row("x", tmp_path / "missing.json", None)["outcome"] == "failed"
    sc = tern()
    write_outputs(run(sc), sc, tmp_path / "tables")
    row = dem_suite_row("x", fake_run(tmp_path / "c.json", 1, [8, 8, 8], 1000, 5.0), tmp_path / "tables",
                        expected={"kn": 2e5, "restitution": 0.88})
    assert row["outcome"] == "finished" and row["steps"] == 1000 and row["kn"] == 2e5
    assert 0 <= row["f_min_L"] < row["f_max_L"] <= 1 and row["v_avg_end"] > 0
