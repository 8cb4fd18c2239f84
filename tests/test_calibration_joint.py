"""Joint fits of mu(I) and phi(I) over chute and plane-shear points: on synthetic data with a
known noise they give back the parameters and their one-sigma, and the shear points pin what
the chutes alone leave open (mu_m, I0)."""

import math

import numpy as np
import pandas as pd
import pytest

from analysis.calibration import rheology as cal
from continuum.closures import mu_of_I

TRUE = {"mu_s": 0.36, "mu_m": 0.95, "I0": 0.45, "phi_max": 0.60, "beta": 0.20}
# one case point's one-sigma: mu and phi absolute, I relative (time blocks of a DEM run give about these)
NOISE_MU, NOISE_PHI, NOISE_I = 0.006, 0.002, 0.02


def _point(I_true, rng, shift_mu=0.0):
    """A case point at the true I: measured I, mu, phi with the noise above and its one-sigma."""
    return {"I": I_true * (1 + rng.normal(0, NOISE_I)), "I_se": NOISE_I * I_true,
            "mu": mu_of_I(I_true, TRUE["mu_s"], TRUE["mu_m"], TRUE["I0"]) + shift_mu + rng.normal(0, NOISE_MU),
            "mu_se": NOISE_MU, "phi": TRUE["phi_max"] - TRUE["beta"] * I_true + rng.normal(0, NOISE_PHI),
            "phi_se": NOISE_PHI, "n_blocks": 4}


def _bins(point, n):
    """Bulk bins drawn around a point (only the figure and the chutes-only bins use them)."""
    return pd.DataFrame({"y": np.arange(n) + 2.5, "I": point["I"], "mu": point["mu"], "phi": point["phi"], "bulk": True})


def chute_case(theta, rng, a=0.1, n=10):
    """A steady chute obeying TRUE: its case point at the I where mu(I) = tan(theta)/(1 - a tan)."""
    tan = math.tan(math.radians(theta))
    mu = tan / (1 - a * tan)
    point = _point(TRUE["I0"] * (mu - TRUE["mu_s"]) / (TRUE["mu_m"] - mu), rng)
    summary = {"theta": theta, "state": "steady", "tan_theta": tan, "P_over_sigma_yy": 1 - a * tan,
               "P_over_sigma_yy_sd": 0.01, "n_bulk_bins": n, "tau_over_sigma_yy": tan, "point": point}
    return summary, _bins(point, n)


def shear_case(I_target, rng, n=12, state="steady", shift_mu=0.0):
    point = _point(I_target, rng, shift_mu)
    return {"case": f"shear-I{I_target:g}", "state": state, "kind": "shear", "theta": None, "point": point}, _bins(point, n)


CHUTE_ANGLES = (21, 22, 23, 24, 25, 26)
SHEAR_I = (2e-3, 5e-3, 1e-2, 2e-2, 5e-2, 0.1, 0.2, 0.3, 0.45, 0.6, 1.0)


def joint(rng, shear=True):
    chutes = [chute_case(th, rng) for th in CHUTE_ANGLES]
    shears = [shear_case(i, rng) for i in SHEAR_I] if shear else []
    return cal.calibrate_rheology(chutes, 4, shears)


def test_joint_fit_recovers_parameters_within_their_one_sigma():
    res = joint(np.random.default_rng(11))
    assert res["sources"] == {"chute": 6, "shear": 11}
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
    # the errors are what the points carry: chi-square per degree of freedom about 1
    for fit_name in ("mu_of_I", "phi_of_I"):
        assert 0.3 < res[fit_name]["reduced_chi2"] < 2.0, fit_name
    assert res["I_range"][0] < 2.2e-3 and res["I_range"][1] > 0.9
    assert [p["source"] for p in res["points"]].count("shear") == 11
    # the chutes' own fit kept beside it, and the cells' own (which recovers TRUE by itself); a on the chutes alone
    assert res["chutes_only"]["I_range"][1] < 0.4
    cells = res["shear_only"]["mu_of_I"]
    assert cells["n_points"] == 11
    for k in ("mu_s", "mu_m", "I0"):
        assert cells["values"][k] == pytest.approx(TRUE[k], abs=3 * cells["sd"][k]), k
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
    """Over ten draws (the chutes alone scatter widely in how well they pin mu_m and I0)."""
    rng = np.random.default_rng(13)
    alone, joint_sd = [], []
    for _ in range(10):
        chutes = [chute_case(th, rng) for th in CHUTE_ANGLES]
        pts = cal.case_points(chutes, "chute")
        alone.append(cal.fit_mu_of_I(pts["I"], pts["mu"], pts["mu_se"], pts["I_se"]).sd)
        joint_sd.append(cal.calibrate_rheology(chutes, 4, [shear_case(i, rng) for i in SHEAR_I])["mu_of_I"]["sd"])
    for k in ("mu_m", "I0"):
        assert np.median([j[k] for j in joint_sd]) < 0.3 * np.median([a[k] for a in alone]), k


def test_unsteady_shear_cases_are_left_out_and_named():
    rng = np.random.default_rng(14)
    shears = [shear_case(i, rng) for i in SHEAR_I[:-1]] + [shear_case(1.0, rng, state="wall accelerating")]
    res = cal.calibrate_rheology([chute_case(th, rng) for th in CHUTE_ANGLES], 4, shears)
    assert res["shear"]["cases_rejected"] == {"shear-I1": "wall accelerating"}
    assert "shear-I1" not in res["shear"]["cases_used"] and res["sources"]["shear"] == 10


def test_residuals_flag_a_form_that_misses():
    """Data that do not saturate (mu keeps rising beyond I = 0.3, as DEM is known to): the fit
    bends to follow them and misses around the bend; the ranges flagged lie there, none below I = 0.1."""
    rng = np.random.default_rng(15)
    shears = [shear_case(i, rng, shift_mu=0.5 * max(i - 0.3, 0.0)) for i in SHEAR_I]     # a rise beyond I = 0.3
    res = cal.calibrate_rheology([chute_case(th, rng) for th in CHUTE_ANGLES], 4, shears)
    flagged = {(r["I_low"], r["source"]) for r in res["residuals_by_I"] if r["misfit"]}
    assert flagged and min(lo for lo, _ in flagged) >= 0.1
    assert res["mu_of_I"]["reduced_chi2"] > 2.0          # the scatter says so too (p ~ 0.01 for a form that holds)


def test_mu_fit_range_leaves_out_what_the_form_cannot_follow():
    """A rise beyond I = 0.5 that mu(I) cannot follow: fitted to I <= 0.5 the parameters come
    back; the residuals (over every point) flag the ranges left out."""
    rng = np.random.default_rng(16)
    shears = [shear_case(i, rng, shift_mu=0.5 * max(i - 0.5, 0.0)) for i in SHEAR_I]
    res = cal.calibrate_rheology([chute_case(th, rng) for th in CHUTE_ANGLES], 4, shears, mu_I_max=0.5)
    fit = res["mu_of_I"]
    assert res["mu_I_range"][1] <= 0.5 and res["I_range"][1] > 0.9
    for k in ("mu_s", "mu_m", "I0"):
        assert fit["values"][k] == pytest.approx(TRUE[k], abs=3 * fit["sd"][k]), k
    assert fit["reduced_chi2"] < 2.0
    flagged = {r["I_low"] for r in res["residuals_by_I"] if r["misfit"]}
    assert flagged and min(flagged) >= 0.45
