"""Joint fits of mu(I) and phi(I) over chute and plane-shear points: on synthetic data with a
known noise they give back the parameters and their one-sigma, and the shear points pin what
the chutes alone leave open (mu_m, I0)."""

import math

import numpy as np
import pandas as pd
import pytest

from analysis import calibration as cal
from continuum.closures import mu_of_I

TRUE = {"mu_s": 0.36, "mu_m": 0.95, "I0": 0.45, "phi_max": 0.60, "beta": 0.20}
NOISE_MU, NOISE_PHI = 0.01, 0.004


def chute_case(theta, rng, a=0.1, n=10):
    """A steady chute obeying TRUE (I in its bulk bins about 5 % apart, noise as given)."""
    tan = math.tan(math.radians(theta))
    mu = tan / (1 - a * tan)
    I_ss = TRUE["I0"] * (mu - TRUE["mu_s"]) / (TRUE["mu_m"] - mu)
    I = I_ss * (1 + rng.normal(0, 0.05, n))
    prof = pd.DataFrame({"y": np.arange(n) + 2.5, "I": I,
                         "mu": mu_of_I(I, TRUE["mu_s"], TRUE["mu_m"], TRUE["I0"]) + rng.normal(0, NOISE_MU, n),
                         "phi": TRUE["phi_max"] - TRUE["beta"] * I + rng.normal(0, NOISE_PHI, n), "bulk": True})
    summary = {"theta": theta, "state": "steady", "tan_theta": tan, "P_over_sigma_yy": 1 - a * tan,
               "P_over_sigma_yy_sd": 0.01, "n_bulk_bins": n, "tau_over_sigma_yy": tan}
    return summary, prof


def shear_case(I_target, rng, n=12, state="steady"):
    I = I_target * (1 + rng.normal(0, 0.05, n))
    prof = pd.DataFrame({"y": np.arange(n) + 2.25, "I": I, "d_mix": 1.0,
                         "mu": mu_of_I(I, TRUE["mu_s"], TRUE["mu_m"], TRUE["I0"]) + rng.normal(0, NOISE_MU, n),
                         "phi": TRUE["phi_max"] - TRUE["beta"] * I + rng.normal(0, NOISE_PHI, n), "bulk": True})
    return {"case": f"shear-I{I_target:g}", "state": state, "kind": "shear", "theta": None}, prof


CHUTE_ANGLES = (21, 22, 23, 24, 25, 26)
SHEAR_I = (1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 0.6, 1.0)


def joint(rng, shear=True):
    chutes = [chute_case(th, rng) for th in CHUTE_ANGLES]
    shears = [shear_case(i, rng) for i in SHEAR_I] if shear else []
    return cal.calibrate_rheology(chutes, 4, shears)


def test_joint_fit_recovers_parameters_within_their_one_sigma():
    res = joint(np.random.default_rng(11))
    assert res["sources"] == {"chute": 60, "shear": 96}
    for fit_name, names in (("mu_of_I", ("mu_s", "mu_m", "I0")), ("phi_of_I", ("phi_max", "beta"))):
        fit = res[fit_name]
        for k in names:
            assert fit["values"][k] == pytest.approx(TRUE[k], abs=3 * fit["sd"][k]), k
            assert fit["sd"][k] < 0.15 * TRUE[k], k          # the target: 15 % or better
        # the full covariance: a symmetric correlation matrix with a unit diagonal
        corr = np.array(fit["correlation"])
        assert corr.shape == (len(names), len(names))
        assert np.allclose(corr, corr.T) and np.allclose(np.diag(corr), 1.0)
    # mu_m and I0 trade off: strongly positively correlated even with the shear points
    assert res["mu_of_I"]["correlation"][1][2] > 0.5
    assert res["mu_of_I"]["rms_residual"] == pytest.approx(NOISE_MU, rel=0.15)
    assert res["phi_of_I"]["rms_residual"] == pytest.approx(NOISE_PHI, rel=0.15)
    assert res["I_range"][0] < 1.2e-3 and res["I_range"][1] > 0.9
    # the chutes' own fit kept beside it; a on the chutes alone
    assert res["chutes_only"]["I_range"][1] < 0.4
    assert res["pressure_ratio"]["values"]["a"] == pytest.approx(0.1, abs=0.01)
    assert not any(r["misfit"] for r in res["residuals_by_I"])


def test_reported_one_sigma_is_the_scatter_of_refits():
    """Over 80 noise draws the spread of the fitted values is the one-sigma the fit reports."""
    rng = np.random.default_rng(12)
    draws = [joint(rng) for _ in range(80)]
    for fit_name, names in (("mu_of_I", ("mu_s", "mu_m", "I0")), ("phi_of_I", ("phi_max", "beta"))):
        for k in names:
            values = np.array([d[fit_name]["values"][k] for d in draws])
            reported = np.mean([d[fit_name]["sd"][k] for d in draws])
            assert np.std(values, ddof=1) == pytest.approx(reported, rel=0.25), (k, np.std(values), reported)
            assert np.mean(values) == pytest.approx(TRUE[k], abs=3 * reported / math.sqrt(len(draws)) + 0.2 * reported)


def test_shear_points_pin_what_the_chutes_leave_open():
    rng = np.random.default_rng(13)
    chutes = [chute_case(th, rng) for th in CHUTE_ANGLES]
    alone = cal.fit_mu_of_I(*(np.concatenate([p["I"] for _, p in chutes]), np.concatenate([p["mu"] for _, p in chutes])))
    res = cal.calibrate_rheology(chutes, 4, [shear_case(i, rng) for i in SHEAR_I])
    for k in ("mu_m", "I0"):
        assert res["mu_of_I"]["sd"][k] < 0.3 * alone.sd[k], k


def test_unsteady_shear_cases_are_left_out_and_named():
    rng = np.random.default_rng(14)
    shears = [shear_case(i, rng) for i in SHEAR_I[:-1]] + [shear_case(1.0, rng, state="wall accelerating")]
    res = cal.calibrate_rheology([chute_case(th, rng) for th in CHUTE_ANGLES], 4, shears)
    assert res["shear"]["cases_rejected"] == {"shear-I1": "wall accelerating"}
    assert "shear-I1" not in res["shear"]["cases_used"] and res["sources"]["shear"] == 84


def test_residuals_flag_a_form_that_misses():
    """Data that do not saturate (mu keeps rising beyond I = 0.3, as DEM is known to): the fit
    bends to follow them and misses around the bend; the ranges flagged lie there, none below I = 0.1."""
    rng = np.random.default_rng(15)
    shears = []
    for i in SHEAR_I:
        s, p = shear_case(i, rng)
        p["mu"] += 0.5 * np.clip(p["I"] - 0.3, 0, None)     # a rise beyond I = 0.3
        shears.append((s, p))
    res = cal.calibrate_rheology([chute_case(th, rng) for th in CHUTE_ANGLES], 4, shears)
    flagged = {(r["I_low"], r["source"]) for r in res["residuals_by_I"] if r["misfit"]}
    assert flagged and min(lo for lo, _ in flagged) >= 0.1


def test_mu_fit_range_leaves_out_what_the_form_cannot_follow():
    """A rise beyond I = 0.5 that mu(I) cannot follow: fitted to I <= 0.5 the parameters come
    back; the residuals (over every point) flag the ranges left out."""
    rng = np.random.default_rng(16)
    shears = []
    for i in SHEAR_I:
        s, p = shear_case(i, rng)
        p["mu"] += 0.5 * np.clip(p["I"] - 0.5, 0, None)
        shears.append((s, p))
    res = cal.calibrate_rheology([chute_case(th, rng) for th in CHUTE_ANGLES], 4, shears, mu_I_max=0.5)
    fit = res["mu_of_I"]
    assert res["mu_I_range"][1] <= 0.5 and res["I_range"][1] > 0.9
    for k in ("mu_s", "mu_m", "I0"):
        assert fit["values"][k] == pytest.approx(TRUE[k], abs=3 * fit["sd"][k]), k
    assert fit["rms_residual"] == pytest.approx(NOISE_MU, rel=0.2)
    flagged = {r["I_low"] for r in res["residuals_by_I"] if r["misfit"]}
    assert flagged and min(flagged) >= 0.45
