"""Model vs DEM comparison on tables with known differences."""

import json

import numpy as np
import pandas as pd
import pytest

from analysis.__main__ import main
from analysis.compare import compare, model_at_dem, write_summary

def test_model_at_dem_interpolates_in_y_and_time(tables):
    mts, mprof = tables.model()
    dts, dprof = tables.dem(df=0.0)
    ts_at, prof_at = model_at_dem(mts, mprof, dts, dprof)
    np.testing.assert_allclose(ts_at["y_com_L"], 5 + 0.01 * dts["t"])
    at50 = prof_at[prof_at["t"] == 50.0]
    y = at50["y"].to_numpy()
    ok = (y > mprof["y"].min()) & (y < mprof["y"].max())
    # linear in y and in time: exactly the DEM's profile (which is the same linear field)
    np.testing.assert_allclose(at50["f_L"].to_numpy()[ok], 0.5 + 0.5 * 0.04 * (y[ok] - 5.0), rtol=1e-12)


def test_written_model_at_dem_reads_back_exactly(tables, tmp_path):
    """The verdicts read the comparison's model_at_dem tables instead of recomputing them: what
    compare writes is, read back, the model at the DEM's times and bins to the last bit."""
    mts, mprof = tables.model()
    dts, dprof = tables.dem()
    mts = mts.assign(y_com_L=mts["y_com_L"] + np.sin(mts["t"]) / 3)     # values that need all 17 digits
    compare(tables.write(tmp_path / "model", mts, mprof), tables.write(tmp_path / "dem", dts, dprof), tmp_path / "cmp")
    model, dem = (tables.write(tmp_path / "m", mts, mprof), tmp_path / "dem")
    ts_at, prof_at = model_at_dem(pd.read_csv(model / "timeseries.csv"), pd.read_csv(model / "profiles.csv"),
                                  pd.read_csv(dem / "timeseries.csv"), pd.read_csv(dem / "profiles.csv"))
    for name, expected in (("timeseries", ts_at), ("profiles", prof_at)):
        read = pd.read_csv(tmp_path / "cmp" / f"model_at_dem_{name}.csv")
        pd.testing.assert_frame_equal(read, expected, check_exact=True)
    assert prof_at["f_L"].isna().any()                                    # bins outside the layer stay NaN


def test_errors_of_known_offsets(tables, tmp_path):
    model = tables.write(tmp_path / "model", *tables.model())
    dem = tables.write(tmp_path / "dem", *tables.dem(sd=True))
    s = compare(model, dem, tmp_path / "cmp", name="case-a")
    assert s["scene"] == "case-a" and s["n_seeds"] == 3
    # f_L offset 0.1 everywhere inside the layer (bins at the very top/bottom edge are NaN)
    assert s["rms_f_L"] == pytest.approx(0.1, rel=1e-9)
    assert s["ycom_max_L"] == pytest.approx(0.2) and s["ycom_rms_S"] == pytest.approx(0.2)
    assert s["ycom_sd_L"] == pytest.approx(0.05)
    assert s["v_avg_rel"] == pytest.approx(0.1) and s["phi_avg_rel"] == pytest.approx(0.0, abs=1e-12)
    assert s["v_avg_sd_rel"] == pytest.approx(0.05)
    perr = pd.read_csv(tmp_path / "cmp" / "profile_errors.csv")
    assert list(perr["t"]) == [0.0, 50.0, 100.0]
    assert (perr["n_bins"] == 20).all()
    # the summary over scenes
    dem2 = tables.write(tmp_path / "dem2", *tables.dem(df=0.0, dy=0.0))
    compare(model, dem2, tmp_path / "cmp2", name="case-b")
    table = write_summary([tmp_path / "cmp", tmp_path / "cmp2"], tmp_path / "summary")
    assert list(table["scene"]) == ["case-a", "case-b"]
    assert table.loc[1, "rms_f_L"] == pytest.approx(0.0, abs=1e-12)
    assert (tmp_path / "summary" / "summary.md").read_text().startswith("| scene")


def test_cli_compare_and_missing_tables(tables, tmp_path, capsys):
    model = tables.write(tmp_path / "model", *tables.model())
    dem = tables.write(tmp_path / "dem", *tables.dem())
    assert main(["compare", "--model", str(model), "--dem", str(dem), "-o", str(tmp_path / "out")]) == 0
    errors = json.loads((tmp_path / "out" / "errors.json").read_text())
    assert errors["summary"]["rms_f_L"] == pytest.approx(0.1, rel=1e-9) and len(errors["profiles"]) == 3
    assert main(["compare", "--model", str(tmp_path / "nope"), "--dem", str(dem), "-o", str(tmp_path / "o2")]) == 2
    assert "timeseries.csv: missing" in capsys.readouterr().err


def test_formulation_differences_of_a_known_offset_and_interpolation(tables):
    from analysis.compare import formulation_differences

    first, _ = tables.model()
    # the second formulation on another time grid, L shifted by a ramp reaching 0.3 at t = 100
    t = np.linspace(0, 100, 7)
    second = pd.DataFrame({"t": t, "y_com_L": 5 + 0.01 * t + 0.003 * t, "y_com_S": 5 - 0.01 * t})
    table = formulation_differences(first, second, ["L", "S"])
    assert table["species"].tolist() == ["L", "S"]
    assert table["max_abs_diff_y_com"].tolist() == pytest.approx([0.3, 0.0], abs=1e-12)


def test_gap_change_ratios_of_two_summaries():
    from analysis.compare import gap_change

    base = {"scene": "x", "ycom_rms_L": 0.4, "rms_phi": 0.02, "phi_avg_rel": 0.05, "n_times": 10, "v_avg_sd_rel": 0.1}
    alt = {"scene": "x", "ycom_rms_L": 0.2, "rms_phi": 0.03, "phi_avg_rel": 0.05, "n_times": 10}
    table = gap_change(base, alt).set_index("measure")
    assert sorted(table.index) == ["phi_avg_rel", "rms_phi", "ycom_rms_L"]     # counts and spreads are no gaps
    assert table["ratio"].to_dict() == pytest.approx({"ycom_rms_L": 0.5, "rms_phi": 1.5, "phi_avg_rel": 1.0})


def test_size_classes_merge_equal_diameters_by_inventory():
    from analysis.compare import size_classes

    t = np.linspace(0, 10, 5)
    ts = pd.DataFrame({"t": t, "y_com_L": 8.0 + 0 * t, "y_com_Ma": 4.0 + t, "y_com_Mb": 7.0 + t, "y_com_S": 2.0 + 0 * t})
    classes, names = size_classes(ts, ["L", "Ma", "Mb", "S"], [2.0, 1.5, 1.5, 1.0], [0.2, 0.1, 0.2, 0.5])
    assert names == {2.0: "L", 1.5: "Ma+Mb", 1.0: "S"}
    # (0.1 * (4 + t) + 0.2 * (7 + t)) / 0.3 = 6 + t
    assert classes["y_com_Ma+Mb"].to_numpy() == pytest.approx(6.0 + t, abs=1e-12)
    assert classes["y_com_L"].to_numpy() == pytest.approx(8.0) and list(classes.columns) == [
        "t", "y_com_L", "y_com_Ma+Mb", "y_com_S"]


def test_flow_state_tells_an_arrested_layer():
    from analysis.compare import flow_state

    t = np.linspace(0, 100, 101)
    assert flow_state(pd.DataFrame({"t": t, "v_avg": 2.0 * (1 - np.exp(-t / 20))})) == "flowing"
    creep_then_stop = np.where(t < 50, 0.5, 0.01)
    assert flow_state(pd.DataFrame({"t": t, "v_avg": creep_then_stop})) == "arrested"


def _nan_row(ts, prof):
    ts.loc[40, "y_com_S"] = np.nan
    return ts, prof


def _cut_last_profile(ts, prof):
    return ts, prof.iloc[:-7]


def _short_timeseries(ts, prof):
    return ts[ts["t"] <= 80.0], prof


def _profiles_end_early(ts, prof):
    return ts, prof[prof["t"] < 100.0]


def _nan_profile(ts, prof):
    prof.loc[33, "f_L"] = np.nan
    return ts, prof


@pytest.mark.parametrize("damage, where", [
    (_nan_row, "timeseries.csv: y_com_S: not a finite number in row 41 of 101 (t = 40.0)"),
    (_nan_profile, "profiles.csv: f_L: not a finite number in row 34 of 60 (t = 100.0)"),
    (_cut_last_profile, "profiles.csv: y: the profile at t = 100 has 23 rows, the others 30: table truncated"),
    (_short_timeseries, "timeseries.csv: t: ends at 80, before the DEM's last time 100: table truncated"),
    (_profiles_end_early, "profiles.csv: t: last profile at 0, before the DEM's last profile time 100"),
])
def test_compare_refuses_damaged_model_tables(tables, tmp_path, capsys, damage, where):
    model = tables.write(tmp_path / "model", *damage(*tables.model()))
    dem = tables.write(tmp_path / "dem", *tables.dem())
    assert main(["compare", "--model", str(model), "--dem", str(dem), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"{model / where.split(':')[0]}:{where.split(':', 1)[1]}" in err
    assert not (tmp_path / "out").exists()


def test_compare_refuses_a_table_cut_inside_a_line(tables, tmp_path, capsys):
    model = tables.write(tmp_path / "model", *tables.model())
    text = (model / "timeseries.csv").read_text()
    (model / "timeseries.csv").write_text(text[: text.rindex("\n", 0, len(text) - 1) + 5])
    dem = tables.write(tmp_path / "dem", *tables.dem())
    assert main(["compare", "--model", str(model), "--dem", str(dem), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"{model / 'timeseries.csv'}: " in err and "not a finite number in row 101 of 101" in err
