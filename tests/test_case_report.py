"""One DEM case against its model (analysis.case_report): the comparison's facts for the
captions and its five figures, from known tables and a synthetic run."""

import json
from pathlib import Path

import numpy as np
import pytest

from analysis.case_report import compare_case
from scene import load_scene


def test_compare_case_gives_the_facts_and_figures(tables, make_dem_run, run_scene_file, tmp_path):
    sc = load_scene(run_scene_file).at_variant("small")
    model = tables.write(tmp_path / "model", *tables.model())
    dem = tables.write(tmp_path / "dem", *tables.dem(sd=True))
    runs = []
    for seed in (1, 2):
        run_dir = make_dem_run(tmp_path / f"seed{seed}", seed=seed)
        complete = run_dir / "complete.json"
        complete.write_text(json.dumps({"n_atoms": {"flowing": 64}, "wall_time_s_this_attempt": 10.0 * seed,
                                        "ranks": 2}))
        runs.append(complete)
    model_run = tmp_path / "model" / "run.json"
    model_run.write_text(json.dumps({"cells": 30, "wall_time_s": 0.5, "rhs_evaluations": 123}))
    report = compare_case(sc, "tiny-run.small", model, dem, tmp_path / "cmp", runs, model_run)
    facts = report.facts
    assert facts["case"] == "tiny-run.small" and facts["variant"] == "small"
    assert facts["seeds"] == 2 and facts["dem_atoms"] == 64 and facts["dem_ranks"] == 2
    assert facts["dem_wall_time_s"] == pytest.approx(30.0)
    assert facts["model_cells"] == 30 and facts["model_rhs_evaluations"] == 123
    assert facts["depth"] == 4 and facts["t_end"] == 40
    # the comparison's errors (y_com offset 0.2 of the DEM tables) and its tables on disk
    assert facts["errors"]["ycom_max_L"] == pytest.approx(0.2) and "scene" not in facts["errors"]
    assert (tmp_path / "cmp" / "errors.json").is_file()
    assert sorted(report.figures) == ["phi", "profiles", "snapshots", "vavg", "ycom"]
    # the snapshots: the start, half-way and the end of the run, one panel each
    assert [ax.get_title() for ax in report.figures["snapshots"].axes] == ["t = 0", "t = 20", "t = 40"]


def test_overlay_differences_match_size_classes_by_diameter():
    """A quaternary whose medium species (Ma, Mb) share one size against the ternary: the class
    Ma+Mb (inventory-weighted) is compared with M and named M."""
    import pandas as pd

    from analysis.compare import overlay_differences

    t = np.linspace(0, 10, 11)
    tern = {"species": ["L", "M", "S"], "diameters": [2.0, 1.5, 1.0], "fractions": [1 / 3] * 3,
            "timeseries": pd.DataFrame({"t": t, "y_com_L": 6 + 0.1 * t, "y_com_M": 5.0 + 0 * t, "y_com_S": 4 - 0.1 * t})}
    quat = {"species": ["L", "Ma", "Mb", "S"], "diameters": [2.0, 1.5, 1.5, 1.0], "fractions": [1 / 3, 1 / 6, 1 / 6, 1 / 3],
            "timeseries": pd.DataFrame({"t": t, "y_com_L": 6 + 0.1 * t, "y_com_Ma": 5.2 + 0 * t,
                                        "y_com_Mb": 5.0 + 0 * t, "y_com_S": 4 - 0.12 * t})}
    overlay = {"name": "quat-vs-tern", "cases": ("quat", "tern"), "legend": ("quaternary", "ternary")}
    table, pairs = overlay_differences([overlay], {"quat": quat, "tern": tern})
    assert table["species"].tolist() == ["L", "M", "S"]
    np.testing.assert_allclose(table["max_abs_diff_y_com"], [0.0, 0.1, 0.2], atol=1e-12)
    assert pairs[0]["worst"] == pytest.approx(0.2) and pairs[0]["diameters"] == [2.0, 1.5, 1.0]
    assert set(table["pair"]) == {"quat-vs-tern"} and set(table["first"]) == {"quat"}


def test_restart_state_is_the_nearest_profile_with_its_frame_s_height(tables):
    from analysis.compare import restart_state

    dem_ts, dem_prof = tables.dem()
    dem_ts["h"] = 10.0 + 0.01 * dem_ts["t"]
    state, t = restart_state(dem_ts, dem_prof, 60.0)
    assert t == 50.0 and set(state["t"]) == {50.0} and len(state) == 24
    assert set(state["h"]) == {10.5}
    assert list(state.columns) == ["t", "y", "phi", "v", "f_L", "f_S", "h"]


def test_compare_phi_composition_tables_both_models_and_the_gap(tables, run_scene_file, tmp_path):
    from analysis.calibration.phi_composition import compare_phi_composition

    sc = load_scene(run_scene_file)
    paper = tables.write(tmp_path / "model", *tables.model())
    ts, prof = tables.model()
    ts["y_com_L"] += 0.1                          # the option's model nearer the DEM (0.2 above)
    ts["y_com_S"] -= 0.1
    option = tables.write(tmp_path / "model_phicomp", ts, prof)
    dem = tables.write(tmp_path / "dem", *tables.dem())
    result = compare_phi_composition(sc, "tiny", paper, option, dem, tmp_path / "out")
    assert result.table["model"].tolist() == ["phi_max (paper)", "phi_max(f)"]
    assert result.table["chi_phi"].tolist() == [sc.params["chi_phi"]] * 2
    np.testing.assert_allclose(result.table["ycom_max_L"], [0.2, 0.1])
    gap = result.gap.set_index("measure")
    assert gap.loc["ycom_rms_L", "ratio"] == pytest.approx(0.5)
    assert (tmp_path / "out" / "model" / "errors.json").is_file()
    assert (tmp_path / "out" / "model_phicomp" / "errors.json").is_file()


def test_dem_state_restart_keeps_the_inventory_and_starts_from_the_binned_dem_state(tmp_path):
    """The model restarted from a DEM state (rule restart_scene, as tern-2-lnb's): the binned
    seed-mean state at the nearest profile time becomes the initial table, rescaled to the scene's
    fractions; the run starts at that time from that state and keeps the inventory to round-off."""
    import pandas as pd

    from analysis.compare import restart_state
    from continuum import run
    from scene import write_scene

    y = np.arange(0.25, 6.5, 0.5)                    # bins above the layer's 6 d_s too (empty)
    h = 6.0
    rows = []
    for t in (0.0, 150.0, 200.0):
        f_L = np.where(y < 2.0, 0.9, 0.3) if t > 0 else np.full(y.size, 0.5)   # large near the base
        rows.append(pd.DataFrame({"t": t, "y": y, "phi": np.where(y < h, 0.58, np.nan), "v": 0.3 * y,
                                  "f_L": np.where(y < h, f_L, np.nan), "f_S": np.where(y < h, 1 - f_L, np.nan)}))
    dem_prof = pd.concat(rows, ignore_index=True).dropna()
    dem_ts = pd.DataFrame({"t": [0.0, 150.0, 200.0], "h": [h, h + 0.1, h + 0.2]})
    state, t_near = restart_state(dem_ts, dem_prof, 190.0)
    assert t_near == 200.0 and set(state["h"]) == {h + 0.2}
    table = tmp_path / "initial_state.csv"
    state.to_csv(table, index=False)
    sc = load_scene(Path(__file__).parent / "data" / "scenes" / "tiny-model.yaml")
    sc = sc.with_changes(species=[{"name": "L", "d": 1.5, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
                         theta=27, depth=5, t_end=220.0, output={"profile_times": [200.0, 220.0]},
                         init={"table": str(table), "time": t_near, "inventory": "renormalise"})
    assert any("renormalis" in n or "rescal" in n for n in sc.notes)     # the run says it rescaled
    write_scene(sc, tmp_path / "scene.yaml")                  # as restart_scene writes it, and reloads
    sc = load_scene(tmp_path / "scene.yaml")
    result = run(sc)
    assert result.t[0] == pytest.approx(200.0)
    # the inventory is the scene's, to round-off, from the restart on
    assert result.stats["inventory_error"] < 1e-10 and result.stats["sum_f_error"] < 1e-12
    # the start is the DEM's state: large near the base, rescaled towards the 0.5 inventory
    y_cells = result.xi * result.h[0]
    f_L0 = result.f[0, 0]
    assert f_L0[y_cells < 1.5].min() > 0.75 and f_L0[y_cells > 3.0].max() < 0.45


def test_dem_state_restart_output_times_have_one_row_per_time():
    """A model restarted from a DEM state outputs from the restart time: every timeseries_dt,
    the profile times and t_end, each once. tern-3-lnb's small restart (t = 300 to 600, dt 1.2)
    had a grid point at 599.9999999999 beside t_end: two rows at t = 600, which broke the
    numerical-error table's row matching (2026-12-24)."""
    from continuum.solver import output_times

    sc = load_scene(Path(__file__).parents[1] / "config" / "scenes" / "tern-3-lnb.yaml").at_variant("small")
    for t0 in (0.0, 300.0, 460.0, 123.4):
        times = output_times(sc, t0)
        assert times[0] == t0 and times[-1] == sc.t_end == 600.0
        assert np.diff(times).min() > 0.1 and np.unique(times.round(9)).size == times.size
        assert {t for t in (0.0, 200.0, 300.0, 400.0, 500.0) if t >= t0} <= set(times)
    assert output_times(sc, 300.0).size == 251 + 2          # 300 + k 1.2 to 600, and 400 and 500 between


def test_dem_state_well_mixed_time_is_where_the_species_centres_of_mass_are_closest():
    """``dem.restart_model_at: well_mixed`` restarts at the DEM's own well-mixed point (the paper's
    t = 1000): layers started large-near-base interdiffuse, L rising and S sinking linearly, so
    their y_com spread |y_L - y_S| is smallest where the lines cross, and grows after as L rises
    on; a run that ends before they cross is refused."""
    import pandas as pd

    from analysis.dem.tables import well_mixed_time
    from scene import SceneError

    t = np.arange(0.0, 801.0, 10.0)
    y_L = 2.0 + 0.012 * t                            # crosses y_S at t = 10 / 0.02 = 500
    y_S = 12.0 - 0.008 * t
    ts = pd.DataFrame({"t": t, "h": 15.0, "y_com_L": y_L, "y_com_M": 7.0 + 0.002 * (t - 500.0),
                       "y_com_S": y_S, "y_com_L_sd": 0.5, "y_com_S_sd": 0.5})
    assert well_mixed_time(ts) == 500.0              # all three cross there: spread 0
    ts["y_com_M"] = 9.0                              # M above the crossing: spread 1 there, more elsewhere
    spread = np.maximum.reduce([y_L, np.full_like(t, 9.0), y_S]) - np.minimum.reduce([y_L, np.full_like(t, 9.0), y_S])
    assert well_mixed_time(ts) == t[np.argmin(spread)] == 500.0
    with pytest.raises(SceneError, match="dem.restart_model_at.*longer t_end"):
        well_mixed_time(ts[ts["t"] <= 400.0])         # still mixing at the run's end
