"""The verdicts' statistic (analysis.verdicts.statistic, rules, setup, mutations): known answers,
the false-alarm rate on synthetic seed sets of a realistic seed covariance, the detectable error
against a simulation, nothing but statistical terms in u_val, and injected model errors on tiny
data (``pytest -k false_alarm``, ``-k detectable``, ``-k mutation``)."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis.verdicts import mutations as mut
from analysis.verdicts import rules, setup, statistic as st

ALPHA, POWER = 0.05, 0.8


def seed_sets(rng, draws, n_seeds, times, offset_sd, ar_sd, phi):
    """Seed noise as the DEM shows it: a persistent offset per seed plus AR(1) noise in time
    (stationary sd ``ar_sd``, lag-one correlation ``phi``), shape (draws, seeds, times)."""
    offsets = rng.normal(0, offset_sd, (draws, n_seeds, 1))
    x = np.empty((draws, n_seeds, times))
    x[..., 0] = rng.normal(0, ar_sd, (draws, n_seeds))
    kicks = rng.normal(0, ar_sd * math.sqrt(1 - phi ** 2), (draws, n_seeds, times))
    for k in range(1, times):
        x[..., k] = phi * x[..., k - 1] + kicks[..., k]
    return offsets + x


# --- known answers ------------------------------------------------------------------------------------
def test_known_answer_of_the_statistic_with_seed_noise_only():
    c = st.compare_seeds([1.0, 2.0, 3.0], alpha=ALPHA, power=POWER)
    assert c.E == pytest.approx(2.0)
    assert c.u_D == pytest.approx(1 / math.sqrt(3))             # sd 1 over sqrt(3)
    assert c.u_val == pytest.approx(c.u_D) and c.dof == pytest.approx(2.0)
    assert c.t == pytest.approx(2 * math.sqrt(3))
    assert c.k == pytest.approx(4.302653, rel=1e-6)              # t_{0.975, 2}
    assert c.p_value == pytest.approx(0.0741799, rel=1e-5)       # 2 t_2.sf(3.4641)
    assert c.interval == pytest.approx((2 - 4.302653 / math.sqrt(3), 2 + 4.302653 / math.sqrt(3)), rel=1e-6)
    assert not c.significant


def test_known_answer_with_calibration_and_numerical_terms():
    """u_val = sqrt(u_D^2 + u_input^2 + u_num^2); the dof by Welch-Satterthwaite with u_D at its
    upper-quartile bound: u_D^2 2 / chi2_{0.25, 2} = (1/3) 2 / (-2 ln 0.75)."""
    c = st.compare_seeds([1.0, 2.0, 3.0], 0.4, 0.3, alpha=ALPHA, power=POWER)
    assert c.u_val == pytest.approx(math.sqrt(1 / 3 + 0.16 + 0.09))
    up = (1 / 3) * 2 / (-2 * math.log(0.75))
    assert c.dof == pytest.approx((up + 0.25) ** 2 / (up ** 2 / 2), rel=1e-9)
    assert c.k == pytest.approx(stats.t.ppf(0.975, c.dof), rel=1e-9)
    # one seed cannot be compared; a zero spread with no model-side term has infinite dof
    with pytest.raises(ValueError, match="at least two seeds"):
        st.compare_seeds([1.0], alpha=ALPHA, power=POWER)
    assert st.welch_satterthwaite(0.0, 3, 0.1) == math.inf


def test_a_verdict_reads_agrees_within_x_deviates_or_inconclusive_by_its_power():
    # E = 0.02, u_D = 0.01 / sqrt(3): t 3.46 < k 4.30; X = lambda u_D with lambda(2 dof) = 5.6535
    agrees = rules.judge("y_com_L", [0.01, 0.02, 0.03], signal=1.0, u_input=0.0, u_num=0.0)
    assert agrees.verdict == rules.AGREES
    assert agrees.comparison.detectable == pytest.approx(5.6535 * 0.01 / math.sqrt(3), rel=1e-4)
    assert "agrees within +-0.0326" in agrees.note
    deviates = rules.judge("y_com_L", [0.50, 0.52, 0.54], signal=1.0, u_input=0.0, u_num=0.0)
    assert deviates.verdict == rules.DEVIATES and deviates.comparison.t > deviates.comparison.k
    # the same spread against a signal of 0.06: X = 0.0326 > 0.03 is more than half of it
    weak = rules.judge("y_com_L", [0.01, 0.02, 0.03], signal=0.06, u_input=0.0, u_num=0.0)
    assert weak.verdict == rules.INCONCLUSIVE and "could miss an error of 0.0326" in weak.note
    one = rules.judge("y_com_L", [0.3], signal=1.0)
    assert one.verdict == rules.INCONCLUSIVE and one.comparison is None and "one DEM seed" in one.note


def test_the_level_and_power_are_the_config_schema_defaults():
    schema = rules.read_yaml(rules.CONFIG_SCHEMA)["properties"]["verdicts"]["properties"]
    assert rules.significance() == schema["significance"]["default"] == 0.05
    assert rules.power() == schema["power"]["default"] == 0.8
    assert "z_threshold" not in schema


# --- the false-alarm rate -----------------------------------------------------------------------------
@pytest.mark.parametrize("n_seeds", [3, 5])
def test_false_alarm_rate_at_the_stated_level_with_persistent_offsets_and_ar1_noise(n_seeds):
    """Synthetic DEM drawn around a known model (a rising y_com) with the DEM's seed covariance
    (offsets of sd 0.12 d_s persisting over the run, AR(1) noise of sd 0.08 and lag-one
    correlation 0.9 over 81 frames): the verdict's test deviates in 5 % +- 2 % of 20000 draws,
    with seed noise only and with a calibration error drawn from a band the verdict carries."""
    rng = np.random.default_rng(32 + n_seeds)
    t = np.linspace(0, 400, 81)
    model = 7.0 + 3.0 * (1 - np.exp(-t / 150))
    draws = 20000
    dem = model + seed_sets(rng, draws, n_seeds, t.size, 0.12, 0.08, 0.9)
    summaries = st.seed_summaries(model, dem.reshape(-1, t.size)).reshape(draws, n_seeds)
    seed_only = st.significant(summaries, alpha=ALPHA).mean()
    # the model's calibration error (a third of the seed error, the f_i profiles' ratio) is in the
    # data and in u_input: the verdict's Welch-Satterthwaite test must stay at its level
    u_input = 0.3 * summaries.std() / math.sqrt(n_seeds)
    with_band = st.significant(summaries + rng.normal(0, u_input, (draws, 1)), u_input, alpha=ALPHA).mean()
    for rate in (seed_only, with_band):
        assert 0.03 <= rate <= 0.07, (n_seeds, seed_only, with_band)
    # the old rule (z = |E| / u_D <= 2 at 3 seeds) flagged 15-18 % of these
    if n_seeds == 3:
        z = np.abs(summaries.mean(1)) / (summaries.std(1, ddof=1) / math.sqrt(3))
        assert (z > 2).mean() > 0.15


def test_false_alarm_rate_of_the_whole_verdict_on_synthetic_tables():
    """The same through rules.case_verdicts (seed tables in, verdict rows out): 600 draws of 3
    seeds around the model deviate in 5 % +- 2.5 % of them (binomial sd 0.9 %)."""
    rng = np.random.default_rng(7)
    t = np.linspace(0, 400, 41)
    model = pd.DataFrame({"t": t, "y_com_L": 7.0 + 3.0 * (1 - np.exp(-t / 150))})
    noise = seed_sets(rng, 600, 3, t.size, 0.12, 0.08, 0.8)
    deviates = 0
    for k in range(600):
        seeds = [pd.DataFrame({"t": t, "y_com_L": model["y_com_L"] + noise[k, j]}) for j in range(3)]
        row = rules.case_verdicts("synthetic", model, seeds).iloc[0]
        deviates += row["verdict"] == rules.DEVIATES
    assert 0.025 <= deviates / 600 <= 0.075


# --- the detectable error -----------------------------------------------------------------------------
@pytest.mark.parametrize("n_seeds,ratio", [(3, 0.0), (5, 0.0), (3, 0.5), (5, 1.0)])
def test_detectable_error_is_detected_with_the_stated_power_in_a_simulation(n_seeds, ratio):
    """A model off by X (the detectable error of the true u_val and the verdict's dof) is flagged
    in 80 % of 40000 synthetic seed sets: exactly (noncentral t) with seed noise only, within
    0.05 with a calibration term (Welch-Satterthwaite)."""
    rng = np.random.default_rng(100 + n_seeds)
    sd, draws = 1.0, 40000
    u_D = sd / math.sqrt(n_seeds)
    u_input = ratio * u_D
    u_val = math.hypot(u_D, u_input)
    X = st.detectable_error(u_val, st.welch_satterthwaite(u_D, n_seeds, u_input), ALPHA, POWER)
    summaries = X + rng.normal(0, sd, (draws, n_seeds)) + rng.normal(0, u_input, (draws, 1))
    flagged = st.significant(summaries, u_input, alpha=ALPHA).mean()
    assert flagged == pytest.approx(POWER, abs=0.012 if ratio == 0 else 0.05)


def test_detectable_error_against_the_t_quantile_approximation():
    """lambda of the noncentral t against (t_{1-a/2} + t_{0.8}): 5.65 against 5.36 at 2 dof (the
    approximation drops the far tail and the t's skew), within 1.5 % from 4 dof, and the normal
    limit 2.80 at infinite dof."""
    assert st.detectable_error(1.0, 2, ALPHA, POWER) == pytest.approx(5.6535, rel=1e-3)
    assert st.detectable_error_approx(1.0, 2, ALPHA, POWER) == pytest.approx(5.3633, rel=1e-3)
    for dof in (4, 10, 30):
        assert st.detectable_error(1.0, dof, ALPHA, POWER) == pytest.approx(
            st.detectable_error_approx(1.0, dof, ALPHA, POWER), rel=0.015)
    assert st.detectable_error(1.0, math.inf, ALPHA, POWER) == pytest.approx(1.95996 + 0.84162, rel=1e-4)


def test_detectable_seeds_for_a_stated_error():
    """The seeds a stated error needs (issue 32, item 6): tern-1.5's seed sd of y_com_L (0.258 d_s:
    the full run's 0.149 standard error at 3 seeds) against the 0.45 d_s the segregation drag x 1.3
    moves it: 5 seeds with no model term, 6 with its calibration band (0.082 d_s); where the
    change of the time mean is only 0.19 d_s (the cheap case of the mutation test) with a band of
    0.045, 28; a model term of 0.1 can never be beaten at that error."""
    n = st.seeds_for_detectable(0.45, 0.258, alpha=ALPHA, power=POWER)
    assert n == 5
    assert st.detectable_error(0.258 / math.sqrt(n), n - 1, ALPHA, POWER) <= 0.45 < st.detectable_error(
        0.258 / math.sqrt(n - 1), n - 2, ALPHA, POWER)
    assert st.seeds_for_detectable(0.45, 0.258, alpha=ALPHA, power=POWER, u_model=0.0817) == 6
    # on the present base (the default run of 2026-12-24): seed sd 0.154 d_s, band 0.104, and the
    # 0.44 d_s the drag x 1.3 moves y_com_L: 4 seeds, as config/scenes/tern-1.5.yaml runs
    assert st.seeds_for_detectable(0.44, 0.154, alpha=ALPHA, power=POWER, u_model=0.104) == 4
    assert st.detectable_error(math.hypot(0.154 / 2, 0.104), st.welch_satterthwaite(0.154 / 2, 4, 0.104),
                               ALPHA, POWER) == pytest.approx(0.407, abs=2e-3)
    assert st.seeds_for_detectable(0.19, 0.26, alpha=ALPHA, power=POWER, u_model=0.045) == 28
    assert st.seeds_for_detectable(0.19, 0.26, alpha=ALPHA, power=POWER, u_model=0.1) is None
    # a row says how many seeds would make it conclusive: X to half the signal. Seed sd 0.01,
    # signal 0.06: 3 seeds give X = 0.0326 > 0.03, 4 give 4.30 x 0.005 = 0.0215
    weak = rules.judge("y_com_L", [0.01, 0.02, 0.03], signal=0.06, u_input=0.0, u_num=0.0)
    assert weak.verdict == rules.INCONCLUSIVE and weak.as_row()["seeds_needed"] == 4
    assert st.detectable_error(0.005, 3, ALPHA, POWER) == pytest.approx(0.0215, abs=5e-4)
    # a calibration band of 0.012 alone gives X >= 2.8 x 0.012 > 0.03: no number of seeds
    assert math.isnan(rules.judge("y_com_L", [0.01, 0.02, 0.03], signal=0.06, u_input=0.012).as_row()["seeds_needed"])


# --- nothing but statistical terms in u_val --------------------------------------------------------------
def test_only_statistical_terms_enter_u_val_and_a_resolved_setup_effect_limits_the_verdict():
    """A huge set-up effect (resolved, measured on this case) changes no number of the
    comparison: u_val is exactly sqrt(u_D^2 + u_input^2 + u_num^2) with or without it; the
    verdict becomes 'set-up limited' with the effect beside it, never 'agrees'; unresolved or
    not carried, it changes nothing."""
    rng = np.random.default_rng(3)
    t = np.linspace(0, 100, 21)
    model = pd.DataFrame({"t": t, "y_com_L": 5 + t / 50, "v_avg": 2.0 + 0 * t})
    seeds = [model.assign(y_com_L=model["y_com_L"] + rng.normal(0, 0.05), v_avg=2.0 + rng.normal(0, 0.05))
             for _ in range(4)]
    band = model.assign(y_com_L=0.02, v_avg=0.03)
    numerical = model.assign(y_com_L=1e-4, v_avg=2e-4)
    terms = pd.DataFrame([{"term": "box", "observable": "y_com_L", "unit": "d_s", "value": 3.0, "effect": -3.0,
                           "noise": 0.1, "seeds_variant": 3, "seeds_baseline": 3, "note": ""},
                          {"term": "depth", "observable": "v_avg", "unit": "relative", "value": 0.5, "effect": 0.5,
                           "noise": 0.01, "seeds_variant": 1, "seeds_baseline": 3, "note": ""}])
    effects = setup.setup_effects("here", ["y_com_L", "v_avg"], {"y_com_L": 6.0, "v_avg": 2.0}, scale_terms={"here": terms})
    plain = rules.case_verdicts("here", model, seeds, band, numerical).set_index("observable")
    limited = rules.case_verdicts("here", model, seeds, band, numerical, effects).set_index("observable")
    for obs in ("y_com_L", "v_avg"):
        row = limited.loc[obs]
        assert row["u_val"] == pytest.approx(math.sqrt(row["u_D"] ** 2 + row["u_input"] ** 2 + row["u_num"] ** 2),
                                             rel=1e-12)
        for col in ("E", "u_D", "u_input", "u_num", "u_val", "dof", "t", "detectable"):
            assert row[col] == plain.loc[obs, col], (obs, col)
    assert row["u_input"] == pytest.approx(0.03) and row["u_num"] == pytest.approx(2e-4)
    assert limited.loc["y_com_L", "verdict"] == rules.SETUP_LIMITED
    assert limited.loc["y_com_L", "setup_effect"] == -3.0 and "small_scale_box -3" in limited.loc["y_com_L", "note"]
    # one seed a side: not resolved however large, so v_avg keeps its statistical verdict
    depth = next(e for e in effects if e.term == "small_scale_depth" and e.observable == "v_avg")
    assert depth.effect == pytest.approx(1.0) and not depth.resolved
    assert limited.loc["v_avg", "verdict"] == plain.loc["v_avg", "verdict"] != rules.SETUP_LIMITED
    # the same table for another case: measured on "here" only, so not carried
    elsewhere = setup.setup_effects("there", ["y_com_L"], {"y_com_L": 6.0}, scale_terms={"here": terms})
    box = next(e for e in elsewhere if e.term == "small_scale_box")
    assert not box.limits and box.applies.startswith("not carried: measured on here only")
    assert set(rules.STATISTICAL_TERMS) == {c for c in rules.VERDICT_COLUMNS if c.startswith("u_") and c != "u_val"}
    assert not any(c.startswith("sigma") for c in rules.VERDICT_COLUMNS)


def test_a_setup_effect_is_carried_only_once_a_second_scene_agrees():
    agree = {"a.small": (0.30, 0.05), "b.small": (0.36, 0.05)}
    effect, noise, how = setup.carry(agree, "c.small", ALPHA)
    assert effect == pytest.approx(0.33) and noise == pytest.approx(math.hypot(0.05, 0.05) / 2)
    assert how.startswith("carried from a.small, b.small")
    assert setup.carry(agree, "a.small", ALPHA) == (0.30, 0.05, setup.MEASURED)
    effect, _, how = setup.carry({"a.small": (0.30, 0.05), "b.small": (0.60, 0.05)}, "c.small", ALPHA)
    assert math.isnan(effect) and "disagree" in how
    assert setup.carry({"a.small": (0.3, 0.05)}, "c.small", ALPHA)[2].startswith("not carried")
    # resolved needs the effect above z noise and three seeds a side
    assert setup.is_resolved(0.3, 0.1, 3, ALPHA) and not setup.is_resolved(0.3, 0.1, 2, ALPHA)
    assert not setup.is_resolved(0.19, 0.1, 5, ALPHA)


# --- injected model errors on tiny data --------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny_model_runs():
    """A cheap tern-1.5 (10 d_s, t = 300, 24 cells: 0.2 s a solve), unperturbed and with the
    segregation drag x 1.3 and mu_s + 3 sd, and its calibration band (the committed set)."""
    from continuum import uncertainty as unc
    from continuum.solver import output_times, run
    from scene import load_scene
    from scene.parameter_sets import read_parameter_set_file

    sc = load_scene("config/scenes/tern-1.5.yaml")
    sc = sc.with_changes(depth=10, t_end=300, dem=None,
                         output={**sc.output, "profile_times": [0, 150, 300], "timeseries_dt": 5},
                         model={**sc.model, "numerics": {"cells": 24}})
    fit = read_parameter_set_file("scene/parameters/calibrated.yaml")["fit"]
    times = output_times(sc)
    changed = mut.mutated_values(sc.params, mut.fit_sds(fit))
    runs = {"unperturbed": run(sc, t_eval=times).timeseries()}
    for name, values in changed.items():
        runs[name] = run(sc.with_changes(model={**sc.model, **values}), t_eval=times).timeseries()
    band = unc.linear_band(sc, unc.fitted_covariance(sc, fit), times)
    return runs, band, changed


def test_mutation_of_the_segregation_drag_flips_and_the_unperturbed_model_agrees(tiny_model_runs):
    """Synthetic DEM of 5 seeds made from the unperturbed model plus seed noise (offsets 0.04 d_s,
    AR(1) 0.04, 0.8 a frame; v_avg and h 0.03): the unperturbed model agrees on y_com, the drag
    x 1.3 and / 1.3 models deviate on y_com_L and y_com_S (they move them by more than the
    detectable error), mu_s + 3 sd moves v_avg; each flip is named in the mutation table, the
    rest with their reason. Against synthetic DEM of itself plus resampled seed noise, the
    unperturbed model agrees in at least 95 % of 4000 draws."""
    runs, band, changed = tiny_model_runs
    truth = runs["unperturbed"]
    t = truth["t"].to_numpy()
    rng = np.random.default_rng(5)
    observables = ["y_com_L", "y_com_S", "v_avg", "h"]
    noise = {obs: seed_sets(rng, 1, 5, t.size, 0.04 if obs.startswith("y_com") else 0.03, 0.04, 0.8)[0]
             for obs in observables}
    seeds = [pd.DataFrame({"t": t, **{obs: truth[obs].to_numpy() + noise[obs][j] for obs in observables}})
             for j in range(5)]

    def verdicts(model):
        table = rules.case_verdicts("tiny", model, seeds, band, observables=observables)
        return table

    before = verdicts(truth)
    assert set(before.set_index("observable").loc[["y_com_L", "y_com_S"], "verdict"]) == {rules.AGREES}
    flips = mut.flip_table(before, {name: verdicts(runs[name]) for name in changed}).set_index(
        ["perturbation", "observable"])
    for name in ("segregation drag x 1.3", "segregation drag / 1.3"):
        for obs in ("y_com_L", "y_com_S"):
            row = flips.loc[(name, obs)]
            assert row["flipped"] and row["verdict_after"] == rules.DEVIATES, (name, obs, row["why"])
            assert abs(row["change"]) > row["detectable"]
    assert flips.loc[("mu_s + 3 sd", "v_avg"), "flipped"], flips.loc[("mu_s + 3 sd", "v_avg"), "why"]
    unflipped = flips[~flips["flipped"]]
    assert unflipped["why"].str.match(r"does not respond|power too low|already deviates|agrees|inconclusive").all()
    assert (unflipped["why"].str.startswith("does not respond")).any()      # h does not feel the drag
    for obs in ("y_com_L", "y_com_S"):
        seed_values = rules.seed_matrix(seeds, t, obs)
        u_input = float(band[obs].mean())
        agreement = mut.null_agreement(truth[obs].to_numpy(), seed_values, alpha=ALPHA, u_input=u_input,
                                       draws=4000, rng=np.random.default_rng(9))
        assert agreement >= 0.95, (obs, agreement)
        # without the band the test sits at its level: 95 % +- 1 %
        assert mut.null_agreement(truth[obs].to_numpy(), seed_values, alpha=ALPHA, draws=4000,
                                  rng=np.random.default_rng(9)) == pytest.approx(0.95, abs=0.01)


def test_mutation_values_are_the_drag_scaled_and_mu_s_moved_by_three_sd():
    values = {"c": 2.0, "mu_s": 0.35}
    changed = mut.mutated_values(values, {"mu_s": 0.01})
    assert changed == {"segregation drag x 1.3": {"c": 2.6}, "segregation drag / 1.3": {"c": pytest.approx(2 / 1.3)},
                       "mu_s + 3 sd": {"mu_s": pytest.approx(0.38)}}
    assert "mu_s + 3 sd" not in mut.mutated_values(values, {})
    assert mut.fit_sds({"mu_of_I": {"sd": {"mu_s": 0.01, "I0": 0.03}}, "drag": {"sd": {"c": 0.1}}, "scenes": []}) \
        == {"mu_s": 0.01, "I0": 0.03, "c": 0.1}
