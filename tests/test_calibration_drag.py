"""The drag fit of the calibration (analysis.calibration.drag) on synthetic data: a model whose
y_com rates scale as 1/c recovers the c of the DEM, the bulk bins recover chi_phi, and the
refitted set holds both beside the rheology and the paper's constants."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.calibration.drag import Mixture, fit_drag
from continuum.closures import phi_max_of_composition
from scene import read_scene_file

ROOT = Path(__file__).resolve().parents[1]
C_TRUE, CHI_TRUE = 0.7, 0.03


class FakeModel:
    """y_com_i(t) = y0_i + rate_i t / c: the misfit of the DEM at C_TRUE is least at c = C_TRUE."""

    RATES = {"L": 0.02, "S": -0.02}

    def __init__(self, scene, h_min):
        self.c, self.h_min = scene.params["c"], h_min

    def timeseries(self):
        t = np.linspace(0, 200, 101)
        return pd.DataFrame({"t": t, **{f"y_com_{n}": 6.0 + r * t / self.c for n, r in self.RATES.items()}})


def test_fit_drag_recovers_c_and_chi_phi():
    sc = read_scene_file(ROOT / "config/calibration/binary.yaml")[0].at_variant("small")
    p = sc.params
    fitted = {"mu_of_I": {"values": {k: p[k] for k in ("mu_s", "mu_m", "I0")}},
              "phi_of_I": {"values": {"phi_max": 0.6, "beta": 0.2}},
              "pressure_ratio": {"values": {"a": p["a"]}}}
    rheology = {**fitted, "angles_used": [24.0, 26.0], "angles_rejected": {}, "cases": ["results/calib-mono-24"],
                "per_angle": [{"case": "calib-mono-24", "seeds": [1]}]}
    dem_t = np.linspace(0, 200, 51)
    dem = pd.DataFrame({"t": dem_t, "solid_depth": 7.2,
                        **{f"y_com_{n}": 6.0 + r * dem_t / C_TRUE for n, r in FakeModel.RATES.items()}})
    # bulk bins of varying composition on the composition-dependent packing
    f_L = np.linspace(0.2, 0.8, 9)
    f = np.vstack([f_L, 1 - f_L])
    I = np.linspace(0.05, 0.3, 9)
    phi = phi_max_of_composition(f, sc.diameters, 0.6, CHI_TRUE) - 0.2 * I
    profiles = pd.DataFrame({"bulk": True, "phi": phi, "phi_L": f[0] * phi, "phi_S": f[1] * phi, "I": I})
    solved = []

    def solve(scene, h_min):
        solved.append(h_min)
        return FakeModel(scene, h_min)

    result = fit_drag([Mixture(sc, dem, {}, profiles)], rheology, {"drag_bounds": [0.1, 3.0]},
                      ["results/calib-binary/calibration/bulk.json"], solve)
    assert result.drag.values["c"] == pytest.approx(C_TRUE, abs=1e-2)
    assert result.chi.values["chi_phi"] == pytest.approx(CHI_TRUE, rel=1e-6)
    # every trial holds the DEM's material: solid depth / phi_max of the fit
    assert solved and all(h == pytest.approx(7.2 / 0.6) for h in solved)
    values = result.parameter_set["values"]
    assert values["c"] == result.drag.values["c"] and values["chi_phi"] == result.chi.values["chi_phi"]
    assert values["phi_max"] == 0.6 and values["beta"] == 0.2 and values["lambda1"] == 20.3
    assert result.parameter_set["calibrated"] is True
    assert result.parameter_set["fit"]["scenes"] == ["results/calib-binary/calibration", "results/calib-mono-24"]
    assert result.facts["values"] == values and result.figure is not None
