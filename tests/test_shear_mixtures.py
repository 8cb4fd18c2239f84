"""Mixtures against the monodisperse laws: mean diameters and the deviation measure."""

import numpy as np
import pandas as pd
import pytest

from analysis.calibration.shear import mean_diameters, mixture_deviation
from continuum.closures import mu_of_I

FIT_MU = {"values": {"mu_s": 0.36, "mu_m": 0.9, "I0": 0.4}}
FIT_PHI = {"values": {"phi_max": 0.6, "beta": 0.2}}


def test_mean_diameters_of_a_half_half_binary():
    means = mean_diameters(np.array([[0.5], [0.5]]), [2.0, 1.0])
    assert means["volume"][0] == pytest.approx(1.5)
    assert means["harmonic"][0] == pytest.approx(1 / (0.25 + 0.5))
    # n_L : n_S = 1/8 : 1 -> (2/8 + 1) / (1/8 + 1)
    assert means["number"][0] == pytest.approx((0.25 + 1) / 1.125)


def mixture_case(d_law, n=6, gammadot=0.1, P=10.0):
    """A steady 2:1 binary whose bins follow the mono laws with I built on the mean ``d_law``."""
    f = np.full(n, 0.5)
    phi = np.full(n, 0.58)
    d = mean_diameters(np.vstack([f, 1 - f]), [2.0, 1.0])[d_law]
    I = gammadot * d / np.sqrt(P)
    prof = pd.DataFrame({"y": np.arange(n) + 3.0, "phi": phi, "phi_L": 0.5 * phi, "phi_S": 0.5 * phi,
                         "shear_rate": gammadot, "P": P, "mu": mu_of_I(I, 0.36, 0.9, 0.4), "bulk": True})
    prof["phi"] = 0.6 - 0.2 * I
    prof["phi_L"], prof["phi_S"] = 0.5 * prof["phi"], 0.5 * prof["phi"]
    summary = {"case": f"bin-{gammadot:g}", "state": "steady", "species": ["L", "S"], "diameters": [2.0, 1.0],
               "target_I": float(I[0])}
    return summary, prof


@pytest.mark.parametrize("law", ["volume", "harmonic"])
def test_the_mean_the_data_follow_collapses_them(law):
    cases = [mixture_case(law, gammadot=g) for g in (0.05, 0.3, 1.0, 3.0)]
    table, summary = mixture_deviation(cases, FIT_MU, FIT_PHI)
    assert summary["best"] == law
    assert summary["means"][law]["rms_dmu"] == pytest.approx(0.0, abs=1e-12)
    assert summary["means"][law]["rms_dphi"] == pytest.approx(0.0, abs=1e-12)
    other = "harmonic" if law == "volume" else "volume"
    assert summary["means"][other]["rms_dmu"] > 1e-3
    assert set(table["mean"]) == {"volume", "harmonic", "number"} and len(table) == 12
