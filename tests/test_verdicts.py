"""Verdicts and the calibration band: synthetic DEM with known noise, and the linear propagation
of the parameter covariance against a brute-force ensemble."""

import json

import numpy as np
import pandas as pd
import pytest

from analysis.accuracy.terms import base_slip, slip_excess
from analysis.calibration import rheology as cal
from analysis.verdicts import rules as vd
from continuum import uncertainty as unc
from continuum.closures import mu_of_I
from scene import load_scene


def _seed_tables(rng, truth, offset_sd, noise_sd, n_seeds, t, column="y_com_L"):
    """n_seeds noisy realisations of ``truth`` (a persistent offset each plus white noise), as
    the DEM's per-seed tables hold them."""
    return [pd.DataFrame({"t": t, column: truth + rng.normal(0, offset_sd) + rng.normal(0, noise_sd, t.size)})
            for _ in range(n_seeds)]


@pytest.fixture
def rising_layer():
    t = np.linspace(0, 400, 81)
    return t, 7.0 + 3.0 * (1 - np.exp(-t / 150))          # y_com of a rising species, d_s


def test_a_model_equal_to_the_dem_within_its_noise_agrees_within_its_detectable_error(rising_layer):
    t, truth = rising_layer
    rng = np.random.default_rng(4)
    seeds = _seed_tables(rng, truth, 0.1, 0.05, 4, t)
    model = pd.DataFrame({"t": t, "y_com_L": truth})
    row = vd.case_verdicts("synthetic", model, seeds).iloc[0]
    assert row["verdict"] == vd.AGREES and row["kind"] == vd.VERDICT_ROW and row["n_seeds"] == 4
    # E is minus the seed mean of the seeds' time-mean offsets; u_D their sd over sqrt(4)
    offsets = np.array([float(np.mean(s["y_com_L"] - truth)) for s in seeds])
    assert row["E"] == pytest.approx(-offsets.mean(), rel=1e-9)
    assert row["u_D"] == pytest.approx(offsets.std(ddof=1) / 2, rel=1e-9)
    assert row["dof"] == pytest.approx(3) and row["u_val"] == row["u_D"]
    assert row["detectable"] == pytest.approx(vd.statistic.detectable_error(row["u_D"], 3, 0.05, 0.8), rel=1e-9)
    assert row["signal"] == pytest.approx(np.sqrt(np.mean((np.mean([s["y_com_L"] for s in seeds], 0)
                                                           - np.mean([s["y_com_L"].iloc[0] for s in seeds])) ** 2)),
                                          rel=1e-9)
    assert f"agrees within +-{row['detectable']:.3g}" in row["note"]
    assert np.isnan(row["u_input"]) and "calibration not measured" in row["note"]


def test_a_model_shifted_by_several_u_val_deviates_with_its_interval(rising_layer):
    t, truth = rising_layer
    rng = np.random.default_rng(5)
    seeds = _seed_tables(rng, truth, 0.1, 0.05, 4, t)
    band = pd.DataFrame({"t": t, "y_com_L": np.full(t.size, 0.05)})
    model = pd.DataFrame({"t": t, "y_com_L": truth + 1.0})
    row = vd.case_verdicts("synthetic", model, seeds, model_band_at=band).iloc[0]
    assert row["verdict"] == vd.DEVIATES
    assert row["u_input"] == pytest.approx(0.05)
    assert row["u_val"] == pytest.approx(np.sqrt(row["u_D"] ** 2 + 0.05 ** 2))
    assert row["interval_low"] < 1.0 < row["interval_high"] and row["interval_low"] > 0
    assert row["t"] == pytest.approx(row["E"] / row["u_val"])


def test_one_seed_is_inconclusive_and_says_so(rising_layer):
    t, truth = rising_layer
    band = pd.DataFrame({"t": t, "y_com_L": np.full(t.size, 0.01)})
    for shift in (0.0, 2.0):          # agreeing or far off: without the DEM's own noise, no verdict
        model = pd.DataFrame({"t": t, "y_com_L": truth + shift})
        row = vd.case_verdicts("synthetic", model, [pd.DataFrame({"t": t, "y_com_L": truth})], band).iloc[0]
        assert row["verdict"] == vd.INCONCLUSIVE and "one DEM seed" in row["note"]
        assert row["E"] == pytest.approx(shift) and np.isnan(row["u_val"]) and row["n_seeds"] == 1


def test_slip_limit_measure_is_the_first_bin_over_the_surface_velocity_beyond_the_no_slip_model():
    """Known answers: a Bagnold profile of surface velocity 2 sliding at 0.3 on its base; the model
    the same shape without the slide. Each side's fraction is of its own surface velocity (the
    largest bin velocity below the DEM's layer height), so a model twice as fast in the same
    shape has the same fraction: the measure is of the base, not of the rheology."""
    y = np.arange(0.25, 12, 0.5)                               # bins above the layer (y > h) too
    h = 10.0
    shape = np.where(y < h, 1 - (1 - np.minimum(y, h) / h) ** 1.5, np.nan)
    v_model = 2.0 * shape
    v_dem = 0.3 + 2.0 * shape                                  # the same, sliding at 0.3
    prof = pd.concat([pd.DataFrame({"t": t, "y": y, "v": v_dem}) for t in (0.0, 50.0, 100.0)])
    model = pd.concat([pd.DataFrame({"t": t, "y": y, "v": v_model}) for t in (50.0, 100.0)])
    ts = pd.DataFrame({"t": [0.0, 100.0], "h": [h, h], "v_avg": [1.5, 1.5]})
    slip = base_slip(prof, ts, model)
    assert slip["t"].tolist() == [50.0, 100.0]                # t = 0 (the start) left out
    assert slip["y_first"].iloc[0] == 0.25
    top = 1 - (1 - 9.75 / h) ** 1.5                           # the top bin below h
    np.testing.assert_allclose(slip["v_surface_dem"], 0.3 + 2.0 * top, rtol=1e-12)
    np.testing.assert_allclose(slip["v_surface_model"], 2.0 * top, rtol=1e-12)
    first = 1 - (1 - 0.025) ** 1.5
    np.testing.assert_allclose(slip["model_fraction"], first / top, rtol=1e-12)
    np.testing.assert_allclose(slip["slip_fraction"], (0.3 + 2.0 * first) / (0.3 + 2.0 * top), rtol=1e-12)
    expected = (0.3 + 2.0 * first) / (0.3 + 2.0 * top) - first / top
    # the run's excess: the largest over the profile times (one definition, verdicts and study)
    assert slip_excess(slip) == pytest.approx(expected, rel=1e-12)
    faster = model.assign(v=2.0 * model["v"])                  # another speed, the same shape: no slip change
    assert slip_excess(base_slip(prof, ts, faster)) == pytest.approx(expected, rel=1e-12)
    no_slide = prof.assign(v=np.where(np.isfinite(prof["v"]), prof["v"] - 0.3, np.nan))
    assert slip_excess(base_slip(no_slide, ts, model)) == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(slip_excess(slip.iloc[:0])) and np.isnan(slip_excess(base_slip(prof, ts)))


def test_slip_limit_turns_the_flow_verdicts_into_a_set_up_finding_and_leaves_the_segregation():
    """Above verdicts.slip_limit the flow (v_avg, h) is set-up limited however well the model
    agrees; y_com keeps its verdict; within the limit nothing changes."""
    from analysis.verdicts.setup import OVER_LIMIT, SLIP_TERM, WITHIN_LIMIT, slip_limit_effects

    obs = ["y_com_L", "v_avg", "h"]
    over = slip_limit_effects(obs, 0.08, 0.01, 3, 0.03)
    assert [e.observable for e in over] == ["v_avg", "h"] and all(e.limits for e in over)
    assert {e.as_row("c")["verdict"] for e in over} == {OVER_LIMIT} and over[0].term == SLIP_TERM
    within = slip_limit_effects(obs, 0.02, 0.01, 3, 0.03)
    assert not any(e.limits for e in within) and {e.as_row("c")["verdict"] for e in within} == {WITHIN_LIMIT}
    assert not any(e.limits for e in slip_limit_effects(obs, float("nan"), float("nan"), 1, 0.03))
    # through the verdict: a model that agrees with the DEM on v_avg reads set-up limited above the limit
    rng = np.random.default_rng(3)
    t = np.linspace(0, 300, 61)
    seeds = [pd.DataFrame({"t": t, "v_avg": 2.0 + rng.normal(0, 0.02) + rng.normal(0, 0.01, t.size)})
             for _ in range(4)]
    model = pd.DataFrame({"t": t, "v_avg": np.full(t.size, 2.0)})
    band = pd.DataFrame({"t": t, "v_avg": np.full(t.size, 0.01)})
    free = vd.case_verdicts("c", model, seeds, band, setup=within, observables=["v_avg"]).iloc[0]
    limited = vd.case_verdicts("c", model, seeds, band, setup=over, observables=["v_avg"]).iloc[0]
    assert free["verdict"] == vd.AGREES
    assert limited["verdict"] == vd.SETUP_LIMITED and "slips 0.080 of the surface velocity" in limited["note"]
    assert limited["setup_term"] == SLIP_TERM


def test_judge_refuses_non_finite_summaries():
    with pytest.raises(ValueError, match="finite"):
        vd.judge("v_avg", [0.1, np.nan], 1.0)


def test_the_mu_of_I_fit_records_the_correlation_a_refit_ensemble_shows():
    """The fit's correlation matrix equals the sample correlation of refits to fresh noise."""
    rng = np.random.default_rng(7)
    I = np.linspace(0.03, 0.3, 50)            # the chutes' range: mu_m and I0 strongly correlated
    true = (0.36, 0.8, 0.5)
    fit = cal.fit_mu_of_I(I, mu_of_I(I, *true) + rng.normal(0, 0.004, I.size))
    corr = np.array(fit.correlation)
    assert corr.shape == (3, 3) and np.allclose(np.diag(corr), 1) and np.allclose(corr, corr.T)
    refits = np.array([list(cal.fit_mu_of_I(I, mu_of_I(I, *true) + rng.normal(0, 0.004, I.size)).values.values())
                       for _ in range(150)])
    sample = np.corrcoef(refits.T)
    assert corr[1, 2] > 0.8                   # mu_m and I0 move together
    assert np.abs(corr - sample).max() < 0.15
    assert "correlation" in fit.as_dict()


@pytest.fixture(scope="module")
def cheap_case():
    sc = load_scene("config/scenes/tern-1.5.yaml")
    return sc.with_changes(depth=10, t_end=100, dem=None, output={**sc.output, "profile_times": [0, 50, 100]},
                           model={**sc.model, "velocity": "steady", "numerics": {"cells": 24}})


@pytest.mark.slow
def test_linear_band_matches_a_brute_force_ensemble(cheap_case):
    """Small, strongly correlated uncertainties (linear regime): the sensitivity band equals the
    ensemble sd to its sampling error, and ignoring the correlation gives a different band."""
    names = ("mu_s", "mu_m", "I0", "c")
    mean = np.array([cheap_case.params[n] for n in names])
    # relative to the values (0.5, 2, 5, 1 %), so that the regime stays linear whatever the
    # committed set (absolute ones of 0.05 in I0 were 10 % of the earlier set's I0, 20 % of
    # the set of 2026-12-15, whose mu_m also lies closer to tan theta: v_avg ~ I0 / (mu_m - tan))
    sd = mean * np.array([0.005, 0.02, 0.05, 0.01])
    corr = np.eye(4)
    corr[1, 2] = corr[2, 1] = 0.95
    cov = unc.ParameterCovariance(names, mean, corr * np.outer(sd, sd))
    t = np.linspace(0, 100, 11)
    linear = unc.linear_band(cheap_case, cov, t)
    members = 80
    ensemble = unc.ensemble_band(cheap_case, cov, t, members=members, seed=3)
    late = t >= 50
    for col in ("y_com_L", "y_com_S", "v_avg"):
        lin, ens = linear[col].to_numpy()[late], ensemble[col].to_numpy()[late]
        assert np.all(lin > 0), col
        # sd of a sample sd: sd / sqrt(2 (n - 1)), about 8 % at 80 members; allow 3 of those
        np.testing.assert_allclose(lin, ens, rtol=3 / np.sqrt(2 * (members - 1)), err_msg=col)
    uncorrelated = unc.linear_band(cheap_case, unc.ParameterCovariance(names, mean, np.diag(sd ** 2)), t)
    assert abs(uncorrelated["v_avg"].iloc[-1] / linear["v_avg"].iloc[-1] - 1) > 0.2


def test_covariance_from_a_parameter_set_fit_block(cheap_case):
    fit = {"mu_of_I": {"sd": {"mu_s": 0.02, "mu_m": 0.3, "I0": 0.5},
                       "correlation": [[1, -0.5, -0.4], [-0.5, 1, 0.97], [-0.4, 0.97, 1]]},
           "drag": {"sd": {"c": 0.05}}}
    cov = unc.covariance_from_fit(fit, cheap_case.params)
    assert cov.names == ("mu_s", "mu_m", "I0", "c")
    assert cov.covariance[1, 2] == pytest.approx(0.97 * 0.3 * 0.5)
    assert cov.covariance[0, 3] == 0 and cov.sd[3] == pytest.approx(0.05)
    assert cov.note == ""
    bad = {"mu_of_I": {"sd": {"mu_s": 0.02, "mu_m": 0.3, "I0": 0.5}, "correlation": [[1, 0.2], [0.2, 1]]}}
    with pytest.raises(ValueError, match="symmetric 3x3"):
        unc.covariance_from_fit(bad, cheap_case.params)
    # the committed set records no correlations yet: they are taken as zero, and said so
    no_corr = unc.covariance_from_fit({"mu_of_I": {"sd": fit["mu_of_I"]["sd"]}}, cheap_case.params)
    assert "mu_of_I" in no_corr.note and no_corr.covariance[1, 2] == 0


def _run_tables(folder, t, ycom_dem, ycom_model, v_dem, v_model, sd=None, n_seeds=1):
    """A DEM and a model tables folder pair as the workflow writes them (timeseries and profiles)."""
    for kind, ycom, v in (("dem", ycom_dem, v_dem), ("model", ycom_model, v_model)):
        d = folder / kind
        d.mkdir(parents=True)
        ts = pd.DataFrame({"t": t, "h": 15.0, "v_avg": v, "phi_avg": 0.58, "y_com_L": ycom})
        if kind == "dem":
            ts["n_seeds"] = n_seeds
            if sd is not None:
                for c in ("h", "v_avg", "phi_avg", "y_com_L"):
                    ts[f"{c}_sd"] = sd
        ts.to_csv(d / "timeseries.csv", index=False)
        y = np.array([1.0, 7.0, 13.0])
        prof = pd.DataFrame([{"t": ti, "y": yi, "phi": 0.58, "v": 1.0, "f_L": 1.0} for ti in t[::10] for yi in y])
        prof.to_csv(d / "profiles.csv", index=False)
    return folder / "dem", folder / "model"


def test_small_scale_terms_are_the_change_of_the_model_minus_dem_difference(tmp_path):
    """A deeper layer whose DEM and model both rise more: no term; a base that adds a DEM-only
    offset of 0.4 d_s: that term is 0.4 d_s; a variant that stops flowing: not measured."""
    from analysis.accuracy.study import small_scale_terms

    t = np.linspace(0, 150, 31)
    rise = 3.0 * t / 150
    runs = {
        "small": _run_tables(tmp_path / "small", t, 7 + rise, 7.1 + rise, 2.0, 2.2, sd=0.2, n_seeds=3),
        # twice the depth: twice the y_com and its rise in both, the same model-minus-DEM offset
        "deep": _run_tables(tmp_path / "deep", t, 14 + 2 * rise, 14.1 + 2 * rise, 3.0, 3.3),
        # larger base: the DEM 0.4 d_s lower, the model unchanged
        "box": _run_tables(tmp_path / "box", t, 6.6 + rise, 7.1 + rise, 2.0, 2.2),
        "stopped": _run_tables(tmp_path / "stopped", t, 14 + 0 * rise, 14.1 + 2 * rise, 0.01, 3.3),
    }
    table = small_scale_terms(runs, [("depth", "deep", "small"), ("box", "box", "small"),
                                     ("start_shear", "stopped", "deep")])
    at = table.set_index(["term", "observable"])
    assert at.loc[("depth", "y_com_L"), "value"] == pytest.approx(0.0, abs=1e-12)
    assert at.loc[("box", "y_com_L"), "value"] == pytest.approx(0.4, rel=1e-9)
    assert at.loc[("box", "y_com_L"), "unit"] == "d_s"
    # the seed noise of the change: SE of the 3-seed baseline plus the one-seed variant's sd
    # taken from the baseline's (0.2): sqrt(0.2^2/3 + 0.2^2)
    assert at.loc[("box", "y_com_L"), "noise"] == pytest.approx(np.hypot(0.2 / np.sqrt(3), 0.2), rel=1e-9)
    assert bool(at.loc[("box", "y_com_L"), "resolved"]) is False      # 0.4 < 2 x 0.23
    # signed: freeing the DEM of the small base moves model minus DEM by +0.4 d_s; one seed against three
    assert at.loc[("box", "y_com_L"), "effect"] == pytest.approx(0.4, rel=1e-9)
    assert (at.loc[("box", "y_com_L"), "seeds_variant"], at.loc[("box", "y_com_L"), "seeds_baseline"]) == (1, 3)
    # v_avg: model 10 % above the DEM in both the deep and the small run: no relative change,
    # though the absolute difference grew from 0.2 to 0.3
    assert at.loc[("depth", "v_avg"), "value"] == pytest.approx(0.0, abs=1e-12)
    assert at.loc[("depth", "v_avg"), "unit"] == "relative"
    # two one-seed runs: the noise of their change from the reference's seed sd, twice
    assert at.loc[("start_shear", "y_com_L"), "noise"] == pytest.approx(0.2 * np.sqrt(2), rel=1e-9)
    assert np.isnan(at.loc[("start_shear", "y_com_L"), "value"])
    assert "did not flow" in at.loc[("start_shear", "y_com_L"), "note"]


def test_setup_effects_carry_each_term_in_the_case_units_with_its_sign():
    from analysis.verdicts.setup import setup_effects

    terms = pd.DataFrame([
        {"term": "box", "observable": "y_com_L", "value": 0.4, "effect": -0.4, "noise": 0.1, "unit": "d_s",
         "seeds_variant": 3, "seeds_baseline": 3},
        {"term": "depth", "observable": "v_avg", "value": 0.1, "effect": 0.1, "noise": 0.01, "unit": "relative",
         "seeds_variant": 3, "seeds_baseline": 3},
        {"term": "start_shear", "observable": "v_avg", "value": np.nan, "effect": np.nan, "noise": 0.01,
         "unit": "relative", "seeds_variant": 3, "seeds_baseline": 3, "note": "did not flow"},
    ])
    level = {"y_com_L": 7.5, "v_avg": np.sqrt(12.5)}
    effects = {(e.term, e.observable): e for e in setup_effects("c.small", ["y_com_L", "v_avg"], level,
                                                                scale_terms={"c.small": terms})}
    box = effects[("small_scale_box", "y_com_L")]
    assert box.effect == pytest.approx(-0.4) and box.noise == pytest.approx(0.1) and box.resolved and box.limits
    depth = effects[("small_scale_depth", "v_avg")]
    assert depth.effect == pytest.approx(0.1 * np.sqrt(12.5)) and depth.noise == pytest.approx(0.01 * np.sqrt(12.5))
    shear = effects[("small_scale_start_shear", "v_avg")]
    assert np.isnan(shear.effect) and not shear.limits and shear.as_row("c.small")["verdict"] == "not measured"
    assert np.isnan(effects[("small_scale_box", "v_avg")].effect)       # not in the study's table


def test_each_reference_carries_its_own_scale_effect_and_not_another_s(tmp_path):
    """One scale study per reference scene: a reference's verdicts take the effect measured on
    itself whatever the other reference measured; a case that is no reference takes none while
    the references disagree, their mean once they agree (analysis.verdicts.setup.carry)."""
    from analysis.verdicts.setup import CARRIED, MEASURED, NOT_CARRIED, read_scale_terms, setup_effects

    def table(effect, noise=0.05, note=""):
        return pd.DataFrame([{"term": "box", "observable": "y_com_L", "value": abs(effect), "effect": effect,
                              "noise": noise, "unit": "d_s", "seeds_variant": 3, "seeds_baseline": 3,
                              "note": note}])

    files = [tmp_path / "a.csv", tmp_path / "b.csv"]
    table(-0.4).to_csv(files[0], index=False)
    table(0.6, note="b's note").to_csv(files[1], index=False)
    measured = read_scale_terms([str(f) for f in files], ["a.small", "b.small"])
    assert list(measured) == ["a.small", "b.small"]
    level = {"y_com_L": 7.5}

    def box(case, terms):
        return next(e for e in setup_effects(case, ["y_com_L"], level, scale_terms=terms)
                    if e.term == "small_scale_box")

    for case, effect, own_file in (("a.small", -0.4, files[0]), ("b.small", 0.6, files[1])):
        own = box(case, measured)
        assert own.effect == pytest.approx(effect) and own.applies == MEASURED and own.resolved and own.limits
        # its own study alone (what the workflow gives a reference) says the same
        alone = box(case, read_scale_terms([str(own_file)], [case]))
        assert (alone.effect, alone.noise, alone.applies) == (own.effect, own.noise, own.applies)
    assert box("a.small", measured).note == "" and box("b.small", measured).note == "b's note"
    other = box("c.small", measured)
    assert np.isnan(other.effect) and not other.limits and other.applies.startswith(NOT_CARRIED)
    assert "disagree" in other.applies and other.as_row("c.small")["verdict"] == NOT_CARRIED
    # agreeing references: carried to the other case, their mean with their seeds
    agreeing = {"a.small": table(0.40), "b.small": table(0.44)}
    carried = box("c.small", agreeing)
    assert carried.effect == pytest.approx(0.42) and carried.applies.startswith(CARRIED)
    assert carried.seeds == 3 and carried.resolved and carried.limits
    assert box("a.small", agreeing).effect == pytest.approx(0.40)
    with pytest.raises(ValueError):
        read_scale_terms([str(f) for f in files], ["a.small"])


def _bagnold_run(folder, slide, surface, v_model_surface, t_end=100.0, wall_s=50.0, base_spheres=40):
    """A DEM run (one seed with its complete.json) sliding at ``slide`` on its base, Bagnold shape of
    surface velocity ``surface`` above it, and its no-slip model (surface ``v_model_surface``)."""
    y = np.arange(0.25, 10, 0.5)                               # bins inside the layer
    h = 10.0
    shape = 1 - (1 - y / h) ** 1.5
    t = np.array([0.0, 50.0, 100.0])
    for kind, v, v_avg in (("dem", slide + surface * shape, slide + 0.6 * surface),
                           ("model", v_model_surface * shape, 0.6 * v_model_surface)):
        d = folder / kind
        d.mkdir(parents=True)
        pd.DataFrame({"t": t, "h": h, "v_avg": v_avg, "phi_avg": 0.58, "y_com_L": 5.0}).to_csv(
            d / "timeseries.csv", index=False)
        pd.concat([pd.DataFrame({"t": ti, "y": y, "v": v, "phi": 0.58, "f_L": 1.0}) for ti in t]).to_csv(
            d / "profiles.csv", index=False)
    (folder / "dem/seed1").mkdir()
    (folder / "dem/seed1/complete.json").write_text(json.dumps(
        {"t_end": t_end, "wall_time_s_this_attempt": wall_s, "n_atoms": {"flowing": 500, "base": base_spheres}}))
    return folder / "dem", folder / "model"


def test_slip_limit_base_study_rows_per_scene_with_known_slip_speed_and_cost(tmp_path):
    """The base study on synthetic Bagnold runs: scene A on its own base without slip and on a
    smoother one sliding at 0.3 (surface velocity 2); scene B on its own base sliding at 0.05. Each
    row's slip excess is the Bagnold answer of the slip-limit test, the limit splits them, the
    DEM's speed change is against the scene's own base and the cost is wall time per unit time."""
    from analysis.accuracy.study import base_study
    from analysis.compare import read_tables

    runs = {"A": {"own": _bagnold_run(tmp_path / "a0", 0.0, 2.0, 2.0),
                  "smooth": _bagnold_run(tmp_path / "a1", 0.3, 2.0, 2.0, wall_s=30.0, base_spheres=20)},
            "B": {"own": _bagnold_run(tmp_path / "b0", 0.05, 2.0, 2.0)}}
    tables = {sc: {lab: (read_tables(d), read_tables(m)) for lab, (d, m) in r.items()} for sc, r in runs.items()}
    bases = {"A": {"own": {"d": 2.0, "layers": 2.0}, "smooth": {"d": 1.0, "layers": 1.0}},
             "B": {"own": {"d": 2.0, "layers": 2.0}}}
    costs = {sc: {lab: [d / "seed1/complete.json"] for lab, (d, _) in r.items()} for sc, r in runs.items()}
    table = base_study(tables, bases, costs, slip_limit=0.03).set_index(["scene", "label"])
    first, top = 1 - (1 - 0.025) ** 1.5, 1 - (1 - 0.975) ** 1.5

    def excess(slide):
        return (slide + 2.0 * first) / (slide + 2.0 * top) - first / top

    assert table.loc[("A", "own"), "slip_excess"] == pytest.approx(0.0, abs=1e-12)
    assert table.loc[("A", "smooth"), "slip_excess"] == pytest.approx(excess(0.3), rel=1e-12)
    assert table.loc[("B", "own"), "slip_excess"] == pytest.approx(excess(0.05), rel=1e-12)
    assert table["within_limit"].tolist() == [True, False, excess(0.05) <= 0.03]
    assert table["own_base"].tolist() == [True, False, True]
    # the smoother base: the DEM 0.3 faster on a v_avg of 1.2, the model unchanged
    assert table.loc[("A", "smooth"), "v_avg_dem_change"] == pytest.approx(0.3 / 1.2, rel=1e-12)
    assert table.loc[("A", "smooth"), "v_avg_rel"] == pytest.approx(0.3 / 1.5, rel=1e-12)
    assert table.loc[("A", "own"), "v_avg_rel"] == pytest.approx(0.0, abs=1e-12)
    assert table.loc[("A", "smooth"), "dem_s_per_time"] == pytest.approx(0.3) and \
        table.loc[("A", "smooth"), "base_spheres"] == 20
    assert (table["base_d"].tolist(), table["seeds"].tolist()) == ([2.0, 1.0, 2.0], [1, 1, 1])


def _profile_seeds(rng, y, truth, n_seeds=3, sd=0.05):
    """Per-seed profile tables at t = 0 (mixed) and t = 400 (``truth``), white noise per bin."""
    seeds = []
    for _ in range(n_seeds):
        rows = [pd.DataFrame({"t": t, "y": y, "f_L": f + rng.normal(0, sd, y.size)})
                for t, f in ((0.0, np.full(y.size, 0.5)), (400.0, truth))]
        seed = pd.concat(rows, ignore_index=True)
        seed["f_S"] = 1 - seed["f_L"]
        seeds.append(seed)
    return seeds


def test_profile_verdicts_project_each_seed_on_the_model_s_change():
    """A layer segregated by t = 400 (f_L rising with y): the model equal to the truth agrees; one
    that segregates 1.5 times as much deviates, its E half the RMS change (the over-segregation
    read in RMS units of the model's change: 0.5 of 0.34 over 1.5); bins above h are left out."""
    rng = np.random.default_rng(7)
    y = np.arange(0.25, 16.0, 0.5)
    h = 15.0
    truth = np.clip(0.5 + 0.04 * (y - 7.5), 0, 1)
    seeds = _profile_seeds(rng, y, truth)
    dem_ts = pd.DataFrame({"t": [0.0, 400.0], "h": [h, h]})
    for factor, expected in ((1.0, vd.AGREES), (1.5, vd.DEVIATES)):
        model = seeds[0][["t", "y"]].copy()
        model["f_L"] = np.where(model["t"] > 0, 0.5 + factor * (np.interp(model["y"], y, truth) - 0.5), 0.5)
        model["f_S"] = 1 - model["f_L"]
        table = vd.profile_verdicts("synthetic", model, seeds, dem_ts).set_index("observable")
        row = table.loc["f_L(y) at t=400"]
        assert row["verdict"] == expected, row
        assert "30 bins" in row["note"] and "calibration not measured" in row["note"]   # no band given
        inside = (y > 0) & (y < h)
        change = (truth - 0.5)[inside]
        unit = factor * change / np.linalg.norm(factor * change)
        summaries = [float((model.loc[model["t"] > 0, "f_L"].to_numpy()[inside] - s.loc[s["t"] > 0, "f_L"].to_numpy()
                            [inside]) @ unit / np.sqrt(inside.sum())) for s in seeds]
        assert row["E"] == pytest.approx(np.mean(summaries), rel=1e-9)
        assert row["u_D"] == pytest.approx(np.std(summaries, ddof=1) / np.sqrt(3), rel=1e-9)
        if factor > 1:
            assert row["E"] == pytest.approx(0.5 * np.sqrt(np.mean(change ** 2)), rel=0.1)


def test_profile_verdicts_carry_the_calibration_band_per_bin():
    """The band enters u_input as the projection's bound, sum |u_y| s_y / sqrt(bins): 0.15 in
    every bin gives 0.15 sum |u_y| / sqrt(30); the band at t = 0 does not count."""
    rng = np.random.default_rng(11)
    y = np.arange(0.25, 16.0, 0.5)
    truth = np.clip(0.5 + 0.04 * (y - 7.5), 0, 1)
    seeds = _profile_seeds(rng, y, truth)
    dem_ts = pd.DataFrame({"t": [0.0, 400.0], "h": [15.0, 15.0]})
    model = seeds[0][["t", "y"]].copy()
    model["f_L"] = np.where(model["t"] > 0, np.interp(model["y"], y, truth), 0.5)
    band = model[["t", "y"]].copy()
    band["f_L"] = np.where(band["t"] > 0, 0.15, 10.0)     # a huge band at t = 0 must not count
    row = vd.profile_verdicts("synthetic", model, seeds, dem_ts, band).set_index("observable").loc["f_L(y) at t=400"]
    unit = (truth - 0.5)[y < 15] / np.linalg.norm((truth - 0.5)[y < 15])
    assert row["u_input"] == pytest.approx(0.15 * np.abs(unit).sum() / np.sqrt(30), rel=1e-9)
    assert "calibration not measured" not in row["note"]


def test_linear_bands_of_a_linear_model_are_exact_for_every_table():
    """For tables linear in the parameters, q = A p, the sensitivity band is sqrt(diag(A C A^T))
    to round-off, each table with its own keys, all from the same P + 1 solves."""
    from types import SimpleNamespace

    names = ("mu_s", "I0")
    cov = unc.ParameterCovariance(names, np.array([0.36, 0.3]), np.array([[4e-4, -3e-4], [-3e-4, 9e-4]]))
    A_ts = np.array([[1.0, 2.0], [-3.0, 0.5], [0.0, 4.0]])      # 3 times
    A_prof = np.array([[2.0, -1.0], [0.5, 0.5]])                 # 2 bins
    calls = []

    def solve(sc):
        calls.append(1)
        p = np.array([sc.params[n] for n in names])
        return {"timeseries": pd.DataFrame({"t": [0.0, 1.0, 2.0], "q": A_ts @ p}),
                "profiles": pd.DataFrame({"t": [2.0, 2.0], "y": [0.5, 1.5], "f_L": A_prof @ p})}

    class Case(SimpleNamespace):
        def with_changes(self, model):
            return Case(name=self.name, params=dict(model), model=dict(model))

    case = Case(name="linear", params={"mu_s": 0.36, "I0": 0.3}, model={"mu_s": 0.36, "I0": 0.3})
    bands = unc.linear_bands(case, cov, solve, {"timeseries": ("t",), "profiles": ("t", "y")})
    assert len(calls) == 3
    np.testing.assert_allclose(bands["timeseries"]["q"], np.sqrt(np.diag(A_ts @ cov.covariance @ A_ts.T)), rtol=1e-9)
    np.testing.assert_allclose(bands["profiles"]["f_L"], np.sqrt(np.diag(A_prof @ cov.covariance @ A_prof.T)),
                               rtol=1e-9)
    assert list(bands["profiles"].columns) == ["t", "y", "f_L"] and list(bands["profiles"]["y"]) == [0.5, 1.5]


def test_verdict_page_states_the_rule_it_was_judged_by_and_colours_by_the_worst_verdict():
    from analysis.verdicts.report import COLOURS, verdict_html

    base = {"case": "a", "kind": "verdict", "n_seeds": 3, "note": "", "E": 0.1, "t": 1.0, "u_val": 0.1,
            "detectable": 0.3, "base_slip_fraction": 0.1, "base_slip_excess": 0.05}
    table = pd.DataFrame([{**base, "observable": "v_avg", "verdict": "agrees"},
                          {**base, "observable": "f_L(y) at t=400", "verdict": "deviates", "t": 4.2},
                          {"case": "a", "kind": "set-up", "observable": "v_avg", "verdict": "resolved",
                           "setup_term": "base_slip", "setup_effect": -0.5, "setup_noise": 0.1, "setup_seeds": 3,
                           "setup_applies": "measured on this case", "note": ""}])
    mutations = pd.DataFrame([{"case": "a", "model": "coupled", "perturbation": "segregation drag x 1.3", "observable": "y_com_L",
                               "flipped": True, "why": "flipped", "null_agreement": 0.96}])
    page = verdict_html(table, {"a": []}, mutations=mutations, alpha=0.01, power_=0.9)
    assert "level 0.01" in page and "power 0.9" in page and "u_val</b> = sqrt(u_D" in page
    first_row = page.split("<table id='verdicts'>", 1)[1].split("</tr>", 2)[1]
    assert COLOURS["deviates"] in first_row and "f_L(y) at t=400" in page
    assert "base_slip" in page.split("<table id='setup'>", 1)[1].split("</table>")[0]
    assert "segregation drag x 1.3" in page.split("<table id='mutations'>", 1)[1] and "96.0 %" in page


# --- scripts/verdict_table.py: the table the README and closing notes quote ---------------------------
def _verdict_table(*args):
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "scripts" / "verdict_table.py"
    return subprocess.run([sys.executable, str(script), *map(str, args)], capture_output=True, text=True)


def test_verdict_table_prints_every_row_with_its_interval_and_power_and_counts_per_case(rising_layer, tmp_path):
    t, _ = rising_layer
    rows = [vd.judge("y_com_L", [0.01, 0.02, 0.03], 1.0, u_input=0.0, u_num=0.0).as_row(),
            vd.judge("v_avg", [0.99, 1.0, 1.01], 1.0, u_input=0.02, u_num=0.0).as_row(),
            vd.judge("h", [0.01], 0.01).as_row()]
    table = pd.DataFrame([dict(case="c1", **rows[0]), dict(case="c1", **rows[1]), dict(case="c2", **rows[2])])
    path = tmp_path / "verdicts.csv"
    table.to_csv(path, index=False)
    done = _verdict_table(path)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == ("| case | observable | E | u_D | u_input | u_num | u_val | dof | model error in | X (power) | "
                        "X / signal | seeds for X = signal / 2 | verdict |")
    assert len(lines) == 2 + 3
    # E 0.02 +- 4.30 x 0.00577 (2 dof); X = 5.6535 x 0.00577 = 0.0326
    assert lines[2] == ("| c1 | y_com_L | 0.02 | 0.00577 | 0 | 0 | 0.00577 | 2 | [-0.00484, 0.0448] | 0.0326 | 0.0326 | "
                        "2 | agrees within +-0.033 |")
    assert lines[3].startswith("| c1 | v_avg | 1 |") and lines[3].endswith("| deviates |")
    assert lines[4].endswith("| - | - | - | inconclusive |")
    cases = _verdict_table(path, "--cases").stdout.splitlines()
    assert cases[0] == "| case | seeds | agrees | deviates | set-up limited | inconclusive | largest abs(t) (observable) |"
    assert cases[2].startswith("| c1 | 3 | 1 | 1 | 0 | 0 |") and cases[3] == "| c2 | 1 | 0 | 0 | 0 | 1 | - |"
    mutations = tmp_path / "mutations.csv"
    pd.DataFrame([{"case": "c1", "model": "coupled", "perturbation": "mu_s + 3 sd", "observable": "v_avg",
                   "flipped": True, "why": "flipped"},
                  {"case": "c1", "model": "coupled", "perturbation": "mu_s + 3 sd", "observable": "h", "flipped": False,
                   "why": "does not respond"},
                  {"case": "c1", "model": "restarted from the DEM state", "perturbation": "mu_s + 3 sd",
                   "observable": "v_avg", "flipped": False, "why": "already deviates"}]).to_csv(mutations, index=False)
    printed = _verdict_table("--mutations", mutations).stdout.splitlines()
    assert printed[2:] == ["| c1 | coupled | mu_s + 3 sd | v_avg | h: does not respond |",
                           "| c1 | restarted from the DEM state | mu_s + 3 sd | none | v_avg: already deviates |"]


def test_slip_limit_base_study_printed_per_scene_and_base(tmp_path):
    """``verdict_table.py --bases``: one row per scene and base, the slip excess signed, whether it
    is within the limit, the DEM's speed and its change in per cent, each with its seed noise where
    there is one; a verdicts table is refused as one."""
    path = tmp_path / "roughness.csv"
    pd.DataFrame([{"scene": "s.small", "label": "own base (d = 2 d_s, 2 layer(s))", "own_base": True, "slip_excess": 0.001,
                   "slip_excess_noise": 0.0042, "within_limit": True, "v_avg_dem": 1.5, "v_avg_dem_noise": 0.021,
                   "v_avg_dem_change": 0.0, "v_avg_rel": 0.26, "base_spheres": 33, "dem_s_per_time": 1.2, "seeds": 3},
                  {"scene": "s.small", "label": "base (d = 1 d_s, 1 layer(s))", "own_base": False, "slip_excess": 0.047,
                   "slip_excess_noise": np.nan, "within_limit": False, "v_avg_dem": 2.184, "v_avg_dem_noise": np.nan,
                   "v_avg_dem_change": 0.456, "v_avg_rel": 0.15, "base_spheres": 63, "dem_s_per_time": 1.13,
                   "seeds": 1}]).to_csv(path, index=False)
    done = _verdict_table("--bases", path)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) == 4 and lines[0].startswith("| scene | base | slip excess | within the slip limit |")
    assert lines[2] == ("| s.small | own base (d = 2 d_s, 2 layer(s)) | +0.001 ± 0.004 | yes | 1.500 ± 0.021 | +0% "
                        "| 0.26 | 33 | 1.20 | 3 |")
    assert lines[3] == "| s.small | base (d = 1 d_s, 1 layer(s)) | +0.047 | no | 2.184 | +46% | 0.15 | 63 | 1.13 | 1 |"
    verdicts = tmp_path / "verdicts.csv"
    pd.DataFrame({"case": ["a"], "kind": ["verdict"]}).to_csv(verdicts, index=False)
    refused = _verdict_table("--bases", verdicts)
    assert refused.returncode == 2 and ": scene: column missing: not a base study table" in refused.stderr


def test_scale_study_printed_as_effect_and_noise_per_change_and_observable(tmp_path):
    """``verdict_table.py --scale``: one row per change, effect +- noise per observable (units in
    the header), bold where |effect| > 1.96 noise with 3 seeds a side; a verdicts table is refused."""
    path = tmp_path / "tern-x.small" / "small_scale.csv"
    path.parent.mkdir()
    rows = [("box", "larger box (16 x 16 d_s)", "y_com_L", "d_s", -0.30, 0.10, 3),
            ("box", "larger box (16 x 16 d_s)", "v_avg", "relative", -0.05, 0.04, 3),
            ("depth", "paper depth (28 d_s)", "y_com_L", "d_s", 0.30, 0.10, 2),
            ("depth", "paper depth (28 d_s)", "v_avg", "relative", float("nan"), float("nan"), 2)]
    pd.DataFrame([{"term": t, "variant": v, "observable": o, "unit": u, "effect": e, "noise": n, "seeds_variant": k,
                   "seeds_baseline": 6} for t, v, o, u, e, n, k in rows]).to_csv(path, index=False)
    done = _verdict_table("--scale", path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[:6] == [
        "tern-x.small:", "", "| change | seeds a side | y_com_L (d_s) | v_avg (rel.) |", "|---|---|---|---|",
        "| larger box (16 x 16 d_s) | 3 | **-0.300 ± 0.100** | -0.050 ± 0.040 |",
        "| paper depth (28 d_s) | 2 | +0.300 ± 0.100 | - |"]       # 3 sigma, but two seeds: not resolved
    verdicts = tmp_path / "verdicts.csv"
    pd.DataFrame({"case": ["a"], "kind": ["verdict"]}).to_csv(verdicts, index=False)
    refused = _verdict_table("--scale", verdicts)
    assert refused.returncode == 2 and ": term: column missing: not a scale study table" in refused.stderr


def test_verdict_table_refuses_a_missing_or_foreign_table_in_one_line(tmp_path):
    missing = _verdict_table(tmp_path / "nope.csv")
    other = tmp_path / "other.csv"
    pd.DataFrame({"case": ["a"], "observable": ["h"]}).to_csv(other, index=False)
    foreign = _verdict_table(other)
    for done, field in ((missing, "file"), (foreign, "kind")):
        assert done.returncode == 2
        assert len(done.stderr.strip().splitlines()) == 1 and f": {field}: " in done.stderr
        assert "Traceback" not in done.stderr


def test_each_seed_s_tables_are_read_from_beside_the_seed_means(tmp_path):
    import json

    from analysis.verdicts.seeds import read_seed_tables

    (tmp_path / "dem_analysis.json").write_text(json.dumps({"seeds": [1]}))
    assert read_seed_tables(tmp_path) == (None, None)                  # one seed: the means are it
    (tmp_path / "dem_analysis.json").write_text(json.dumps({"seeds": [1, 3]}))
    for seed, value in ((1, 7.0), (3, 7.5)):
        folder = tmp_path / "seeds" / str(seed)
        folder.mkdir(parents=True)
        pd.DataFrame({"t": [0.0], "y_com_L": [value]}).to_csv(folder / "timeseries.csv", index=False)
        if seed == 1:
            pd.DataFrame({"t": [0.0], "y": [0.5], "f_L": [0.5]}).to_csv(folder / "profiles.csv", index=False)
    with pytest.raises(FileNotFoundError, match="per-seed tables missing"):
        read_seed_tables(tmp_path)
    pd.DataFrame({"t": [0.0], "y": [0.5], "f_L": [0.4]}).to_csv(tmp_path / "seeds/3/profiles.csv", index=False)
    series, profiles = read_seed_tables(tmp_path)
    assert [s["y_com_L"].iloc[0] for s in series] == [7.0, 7.5] and profiles[1]["f_L"].iloc[0] == 0.4


def test_numerical_error_is_the_richardson_estimate_of_the_coarse_run(cheap_case):
    from analysis.verdicts.numerical import numerical_error, refined

    fine = refined(cheap_case)
    assert fine.model["numerics"]["cells"] == 48
    assert fine.model["numerics"]["rtol"] == pytest.approx(cheap_case.model["numerics"]["rtol"] / 10)
    coarse = pd.DataFrame({"t": [0.0, 1.0, 2.0], "y_com_L": [5.0, 5.2, 5.5]})
    finer = pd.DataFrame({"t": [2.0, 1.0, 0.0], "y_com_L": [5.47, 5.2, 5.0]})      # any row order
    error = numerical_error(coarse, finer, ("t",))
    # second order: the coarse run's error is 4/3 of its distance from the finer one
    np.testing.assert_allclose(error["y_com_L"], [0.0, 0.0, 0.04], atol=1e-12)
    assert error["t"].tolist() == [0.0, 1.0, 2.0]


def _judge_inputs(rng, shift_ycom_L=0.0, n_seeds=4, dem_slip=0.0):
    """Tables of one synthetic DEM case (a rising L layer, 4 seeds) and a model that matches it
    (``shift_ycom_L``: the model's y_com_L off by that much; ``dem_slip``: the DEM's velocity
    profile shifted by that much, a base that slips), for ``judge_case``."""
    t = np.arange(0.0, 301.0, 5.0)
    y = np.arange(0.25, 10.0, 0.5)
    h = 10.0
    ycom_L, ycom_S = 5.0 + 1.0 * (1 - np.exp(-t / 100)), 5.0 - 1.0 * (1 - np.exp(-t / 100))
    shape = 1 - (1 - y / h) ** 1.5

    def series(offset):
        return pd.DataFrame({"t": t, "y_com_L": ycom_L + offset, "y_com_S": ycom_S - offset, "v_avg": 2.0 + offset,
                             "phi_avg": 0.58, "h": h})

    def profiles(offset, v):
        rows = []
        for when, f_L in ((0.0, np.full(y.size, 0.5)), (300.0, 0.5 + 0.3 * (y / h - 0.5))):
            rows.append(pd.DataFrame({"t": when, "y": y, "phi": 0.58, "v": v, "f_L": f_L + offset,
                                      "f_S": 1 - f_L - offset}))
        return pd.concat(rows, ignore_index=True)

    seed_ts = [series(rng.normal(0, 0.03)) for _ in range(n_seeds)]
    seed_prof = [profiles(rng.normal(0, 0.005), 2.4 * shape + dem_slip) for _ in range(n_seeds)]
    dem_ts = pd.concat(seed_ts).groupby("t", as_index=False).mean()
    dem_prof = pd.concat(seed_prof).groupby(["t", "y"], as_index=False).mean()
    model_ts = series(0.0).assign(y_com_L=ycom_L + shift_ycom_L)
    model_prof = profiles(0.0, 2.4 * shape)
    band = pd.DataFrame({"t": t, **{c: 0.005 for c in ("y_com_L", "y_com_S", "v_avg", "phi_avg", "h")}})
    band_prof = model_prof[["t", "y"]].assign(f_L=0.002, f_S=0.002, v=0.01, phi=0.001)
    return dict(model_ts=model_ts, band=band, band_prof=band_prof, band_note="", dem_ts=dem_ts, dem_prof=dem_prof,
                model_at_dem_ts=model_ts, model_at_dem_prof=model_prof, dem_seed_ts=seed_ts, dem_seed_prof=seed_prof,
                figure=False)


def test_slip_limit_holds_for_the_restarted_model_s_flow_too():
    """A DEM whose base slips limits the flow verdicts of every no-slip model judged against it:
    the coupled model's and the model restarted from the DEM's state (tern-3-lnb's base slips 3.3 %);
    the scale studies' rows stay the coupled model's, and the transport given the DEM's flow has
    no flow rows to limit."""
    from analysis.verdicts.case import judge_case
    from analysis.verdicts.rules import COUPLED, KINEMATIC, RESTARTED
    from analysis.verdicts.setup import SLIP_TERM

    tables = {}
    for slip in (0.0, 0.2):          # 0.2 over a surface speed of 2.6: 8 % of it
        for model in (COUPLED, RESTARTED, KINEMATIC):
            inputs = _judge_inputs(np.random.default_rng(5), dem_slip=slip)
            tables[slip, model] = judge_case("c.small", ["L", "S"], [1.5, 1.0], **inputs, model=model).table
    for model in (COUPLED, RESTARTED):
        verdict = tables[0.2, model].query("kind == 'verdict'").set_index("observable")["verdict"]
        assert verdict["v_avg"] == verdict["h"] == vd.SETUP_LIMITED, model
        assert verdict["y_com_L"] == vd.AGREES, model                 # the segregation keeps its verdict
        assert SLIP_TERM in set(tables[0.2, model]["setup_term"].dropna()), model
        free = tables[0.0, model].query("kind == 'verdict'").set_index("observable")["verdict"]
        assert free["v_avg"] == vd.AGREES, model
    assert tables[0.2, RESTARTED]["base_slip_excess"].iloc[0] == pytest.approx(
        tables[0.2, COUPLED]["base_slip_excess"].iloc[0])
    assert set(tables[0.2, KINEMATIC]["kind"]) == {"verdict"}
    assert not {"v_avg", "h"} & set(tables[0.2, KINEMATIC]["observable"])


def test_kinematic_rows_judge_the_segregation_alone_and_attribution_names_the_part_at_fault():
    """The transport driven by the DEM's flow gets verdicts on y_com and f_i only (its flow is the
    DEM's), marked by the model column; the pair of verdicts says which part of the model misses."""
    from analysis.verdicts.case import judge_case
    from analysis.verdicts.kinematic import FINDINGS, attribution
    from analysis.verdicts.rules import COUPLED, KINEMATIC

    rng = np.random.default_rng(11)
    coupled = judge_case("c.small", ["L", "S"], [1.5, 1.0], **_judge_inputs(rng), model=COUPLED).table
    # the kinematic model over-segregates L by 0.5 d_s: far beyond the seeds' noise
    kinematic = judge_case("c.small", ["L", "S"], [1.5, 1.0], **_judge_inputs(rng, shift_ycom_L=0.5),
                           model=KINEMATIC).table
    assert set(coupled["model"]) == {COUPLED} and set(kinematic["model"]) == {KINEMATIC}
    assert {"v_avg", "h"} <= set(coupled["observable"]) and "base_slip_limit" in set(coupled["setup_term"].dropna())
    assert set(kinematic["kind"]) == {"verdict"}
    assert set(kinematic["observable"]) == {"y_com_L", "y_com_S", "f_L(y) at t=300", "f_S(y) at t=300"}
    verdict = kinematic.set_index("observable")["verdict"]
    assert verdict["y_com_L"] == vd.DEVIATES
    assert coupled.set_index("observable").loc["y_com_L", "verdict"] == vd.AGREES
    found = attribution(pd.concat([coupled, kinematic], ignore_index=True)).set_index("observable")
    assert found.loc["y_com_L", "finding"] == FINDINGS[(vd.AGREES, vd.DEVIATES)]
    assert set(found.index) == {"y_com_L", "y_com_S", "f_L(y) at t=300", "f_S(y) at t=300"}
    # swapped: the coupled model misses where the DEM's own flow gives the right segregation
    swapped = pd.concat([coupled.assign(model=KINEMATIC), kinematic.assign(model=COUPLED)], ignore_index=True)
    assert attribution(swapped).set_index("observable").loc["y_com_L", "finding"].startswith("the rheology or the coupling")
    assert attribution(coupled).empty


def test_slip_limit_base_study_seed_noise_is_the_standard_error_of_the_seeds_own(tmp_path):
    """Three seeds sliding at 0.2, 0.3 and 0.4 (surface velocity 2) under their mean run: the
    base study's noise columns are the standard errors of each seed's own slip excess and mean
    speed, the Bagnold answers; one seed gives none."""
    from analysis.accuracy.study import base_study
    from analysis.compare import read_tables

    slides = (0.2, 0.3, 0.4)
    mean_dem, model = _bagnold_run(tmp_path / "mean", 0.3, 2.0, 2.0)
    seeds = [read_tables(_bagnold_run(tmp_path / f"seed{k}", s, 2.0, 2.0)[0]) for k, s in enumerate(slides)]
    tables = {"A": {"own": (read_tables(mean_dem), read_tables(model))}}
    costs = {"A": {"own": [mean_dem / "seed1/complete.json"]}}
    bases = {"A": {"own": {"d": 2.0, "layers": 2.0}}}
    first, top = 1 - (1 - 0.025) ** 1.5, 1 - (1 - 0.975) ** 1.5
    excess = [(s + 2.0 * first) / (s + 2.0 * top) - first / top for s in slides]
    row = base_study(tables, bases, costs, 0.03, seeds={"A": {"own": seeds}}).iloc[0]
    assert row["slip_excess_noise"] == pytest.approx(np.std(excess, ddof=1) / np.sqrt(3), rel=1e-9)
    assert row["v_avg_dem_noise"] == pytest.approx(0.1 / np.sqrt(3), rel=1e-9)
    single = base_study(tables, bases, costs, 0.03, seeds={"A": {"own": seeds[:1]}}).iloc[0]
    assert np.isnan(single["slip_excess_noise"]) and np.isnan(single["v_avg_dem_noise"])
    # the figure draws that noise as the error bars of the slip panel (one sigma each side)
    from analysis.accuracy.figures import base_study_figure

    fig = base_study_figure(base_study(tables, bases, costs, 0.03, seeds={"A": {"own": seeds}}), 0.03)
    (segment,) = [seg for bar in fig.axes[0].containers for seg in bar.lines[2][0].get_segments()]
    assert (segment[1, 1] - segment[0, 1]) / 2 == pytest.approx(row["slip_excess_noise"], rel=1e-9)
