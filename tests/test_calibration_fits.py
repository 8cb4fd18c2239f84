"""Calibration fits on synthetic data with noise: they give back the parameters they were made with."""

import math

import numpy as np
import pytest

from analysis.calibration import rheology as cal
from analysis.calibration.bulk import case_point, steady_state, write_bulk
from continuum.closures import mu_of_I, phi_max_of_composition


def test_mu_of_I_fit_recovers_its_parameters():
    rng = np.random.default_rng(1)
    I = np.linspace(0.03, 0.8, 60)
    mu = mu_of_I(I, 0.38, 0.64, 0.28) + rng.normal(0, 0.004, I.size)
    fit = cal.fit_mu_of_I(I, mu)
    for name, true in (("mu_s", 0.38), ("mu_m", 0.64), ("I0", 0.28)):
        assert fit.values[name] == pytest.approx(true, abs=4 * fit.sd[name] + 1e-3), name
        assert 0 < fit.sd[name] < 0.1 * true
    assert fit.rms_residual == pytest.approx(0.004, rel=0.3)


def test_phi_of_I_and_pressure_ratio_fits_recover_their_parameters():
    rng = np.random.default_rng(2)
    I = rng.uniform(0.1, 0.5, 80)
    phi = 0.59 - 0.17 * I + rng.normal(0, 0.003, I.size)
    fit = cal.fit_phi_of_I(I, phi)
    assert fit.values["phi_max"] == pytest.approx(0.59, abs=4 * fit.sd["phi_max"])
    assert fit.values["beta"] == pytest.approx(0.17, abs=4 * fit.sd["beta"])
    tan = np.tan(np.radians([21, 22, 23, 24, 25, 26]))
    ratio = 1 - 0.12 * tan + rng.normal(0, 0.002, tan.size)
    fit_a = cal.fit_pressure_ratio(tan, ratio)
    assert fit_a.values["a"] == pytest.approx(0.12, abs=4 * fit_a.sd["a"])
    assert fit_a.sd["a"] < 0.02


def test_scalar_fit_of_a_drag_like_rate_recovers_c_and_its_uncertainty():
    """y_com(t) relaxing at a rate 1/c: the misfit minimum is at the true c."""
    rng = np.random.default_rng(3)
    t = np.linspace(0, 100, 51)

    def ycom(c):
        return np.vstack([5 + 2 * (1 - np.exp(-t / (10 * c))), 5 - 2 * (1 - np.exp(-t / (10 * c)))])

    dem = ycom(2.5) + rng.normal(0, 0.02, (2, t.size))
    dem[:, 0] = ycom(2.5)[:, 0]          # the state at the tilt is what it is; later frames fluctuate

    def sse(c):
        return cal.ycom_sse(t, dem, t, ycom(c))[0]

    fit = cal.fit_scalar(sse, (0.5, 20.0), n_points=dem.size)
    assert fit.values["c"] == pytest.approx(2.5, abs=max(4 * fit.sd["c"], 0.01))
    assert 0 < fit.sd["c"] < 0.2


def test_composition_dependent_packing_fit_recovers_chi():
    rng = np.random.default_rng(4)
    fL = rng.uniform(0, 1, 100)
    f = np.vstack([fL, 1 - fL])
    I = rng.uniform(0.1, 0.4, 100)
    phi = phi_max_of_composition(f, [2.0, 1.0], 0.58, 0.3) - 0.2 * I + rng.normal(0, 0.002, 100)
    fit = cal.fit_phi_composition(phi, I, f, [2.0, 1.0], 0.58, 0.2)
    assert fit.values["chi_phi"] == pytest.approx(0.3, abs=4 * fit.sd["chi_phi"])
    # one size: no change; 50/50 at 2:1 raises phi_max by chi/8
    assert phi_max_of_composition(np.array([[1.0], [0.0]]), [2, 1], 0.58, 0.3)[0] == 0.58
    assert phi_max_of_composition(np.array([[0.5], [0.5]]), [2, 1], 0.58, 0.3)[0] == pytest.approx(0.58 + 0.3 / 8)


def test_steady_state_tells_steady_accelerating_and_arrested_apart():
    t = np.linspace(0, 200, 101)
    assert steady_state(t, 3 - 3 * np.exp(-t / 20), 80, 0.03, 0.05)[0] == "steady"
    assert steady_state(t, 0.05 * t, 80, 0.03, 0.05)[0] == "accelerating"
    assert steady_state(t, 2 * np.exp(-t / 10), 80, 0.03, 0.05)[0] == "arrested"
    assert steady_state(t[:3], t[:3], 80, 0.03, 0.05)[0] == "too short"


def test_too_few_parameters_or_angles_is_an_error_not_a_fit():
    with pytest.raises(cal.CalibrationError, match="cannot fit"):
        cal.fit_mu_of_I([0.1, 0.2, 0.3], [0.4, 0.45, 0.5])
    summaries = [{"theta": 21, "state": "arrested"}, {"theta": 22, "state": "steady"},
                 {"theta": 26, "state": "accelerating"}]
    with pytest.raises(cal.CalibrationError, match="only 1 steady angle"):
        cal.check_angles(summaries, 4)


def synthetic_case(theta, state, rng, mu_s=0.36, mu_m=0.62, I0=0.3, phi_max=0.6, beta=0.25, a=0.1):
    """(summary, profiles) of a steady monodisperse chute that obeys the given laws, with noise."""
    import pandas as pd

    tan = math.tan(math.radians(theta))
    mu = tan / (1 - a * tan)
    I_ss = I0 * (mu - mu_s) / (mu_m - mu)
    n = 10
    I = I_ss * (1 + rng.normal(0, 0.05, n))
    prof = pd.DataFrame({"y": np.arange(n) + 2.5, "I": I, "mu": mu_of_I(I, mu_s, mu_m, I0) + rng.normal(0, 0.003, n),
                         "phi": phi_max - beta * I + rng.normal(0, 0.002, n), "bulk": True})
    summary = {"theta": theta, "state": state, "tan_theta": tan, "P_over_sigma_yy": 1 - a * tan + rng.normal(0, 0.002),
               "P_over_sigma_yy_sd": 0.01, "n_bulk_bins": n, "tau_over_sigma_yy": tan}
    # its case point: the bins' means, their spread / sqrt(bins) as the one-sigma
    summary["point"] = {k: float(prof[k].mean()) for k in ("I", "mu", "phi")} | {
        f"{k}_se": float(prof[k].std(ddof=1) / math.sqrt(n)) for k in ("I", "mu", "phi")}
    return summary, prof


def test_rheology_calibration_recovers_the_laws_from_steady_cases():
    rng = np.random.default_rng(5)
    cases = [synthetic_case(th, "steady", rng) for th in (21, 22, 23, 24, 25, 26)]
    res = cal.calibrate_rheology(cases, 4)
    mu_fit = res["mu_of_I"]
    assert mu_fit["values"]["mu_s"] == pytest.approx(0.36, abs=max(4 * mu_fit["sd"]["mu_s"], 0.01))
    assert res["phi_of_I"]["values"]["phi_max"] == pytest.approx(0.6, abs=0.01)
    assert res["pressure_ratio"]["values"]["a"] == pytest.approx(0.1, abs=0.03)
    assert res["angles_used"] == [21, 22, 23, 24, 25, 26] and res["angles_rejected"] == {}


def test_a_calibration_without_enough_steady_angles_is_reported_not_written(tmp_path):
    rng = np.random.default_rng(6)
    cases = [synthetic_case(21, "arrested", rng), synthetic_case(22, "steady", rng),
             synthetic_case(23, "steady", rng), synthetic_case(26, "accelerating", rng)]
    dirs = []
    for k, (summary, prof) in enumerate(cases):
        write_bulk(tmp_path / f"case{k}", summary, prof, prof[["y"]].rename(columns={"y": "t"}).assign(v_avg=1.0))
        dirs.append(tmp_path / f"case{k}")
    out, report = tmp_path / "rheology.json", tmp_path / "FAILED.txt"
    with pytest.raises(cal.CalibrationError, match="only 2 steady angle"):
        cal.rheology_from_files(dirs, 4, out, report)
    assert not out.exists()
    text = report.read_text()
    assert "NOT written" in text and "21 deg arrested" in text and "26 deg accelerating" in text


def test_angles_that_do_not_determine_mu_s_are_reported_not_fitted():
    """Steady angles only on the nearly linear part of mu(I): mu_s is not determined."""
    rng = np.random.default_rng(7)
    cases = []
    for th in (25.0, 25.5, 26.0, 26.5):
        summary, prof = synthetic_case(th, "steady", rng, mu_s=0.1, mu_m=2.0, I0=3.0)
        prof["mu"] = 0.39 + 0.45 * prof["I"] + rng.normal(0, 0.02, len(prof))
        cases.append((summary, prof))
    with pytest.raises(cal.CalibrationError, match="do not determine"):
        cal.calibrate_rheology(cases, 4)


def _frames(rng, n_frames, mu=0.45, gammadot=0.3, pressure=10.0, phi=0.58, noise=0.05):
    """Frames of a uniform plane shear (20 bins of 1 d): per frame, tau, P, the shear rate and
    phi each off by an independent relative ``noise`` (what a frame-to-frame DEM scatter is)."""
    from analysis.calibration.stress import StressFrame

    y = np.arange(20) + 0.5
    frames = []
    for k in range(n_frames):
        p, g, f, m = (x * (1 + rng.normal(0, noise)) for x in (pressure, gammadot, phi, mu))
        stress = np.array([np.full(20, p), np.full(20, p), np.full(20, p), np.full(20, m * p)])
        frames.append(StressFrame(t=float(k), phi=np.full(20, f), phi_species=np.full((1, 20), f), v=g * y,
                                  stress=stress, contact=stress))
    return y, frames


def test_case_point_standard_errors_are_the_scatter_of_independent_windows():
    """A case point's time-block standard errors match the spread of its values over 200
    independent windows of the same cell (frames with independent noise), and its values
    are the cell's (mu = tau/P, I = gammadot d/sqrt(P), phi) to within that."""
    rng = np.random.default_rng(21)
    mask = np.zeros(20, bool)
    mask[3:17] = True
    points = []
    for _ in range(200):
        seeds = [_frames(rng, 12) for _ in range(2)]
        points.append(case_point([f for _, f in seeds], seeds[0][0], [1.0], mask, blocks_per_seed=4))
    for key, truth in (("mu", 0.45), ("I", 0.3 / math.sqrt(10.0)), ("phi", 0.58)):
        values = np.array([p[key] for p in points])
        reported = np.mean([p[f"{key}_se"] for p in points])
        assert np.std(values, ddof=1) == pytest.approx(reported, rel=0.2), key
        assert np.mean(values) == pytest.approx(truth, rel=0.01), key
    assert points[0]["n_blocks"] == 8 and len(points[0]["seed_values"]) == 2


def test_a_case_without_standard_errors_is_refused_by_name():
    rng = np.random.default_rng(22)
    summary, prof = synthetic_case(24, "steady", rng)
    summary["point"] |= {"mu_se": float("nan")}
    with pytest.raises(cal.CalibrationError, match="case 24 deg: standard errors"):
        cal.case_points([(summary, prof)], "chute")
