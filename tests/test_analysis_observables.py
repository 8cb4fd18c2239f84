"""Observables from profiles: free surface, bulk band, centres of mass, mean velocity."""

import numpy as np
import pytest

from analysis.dem.observables import bulk_band, cell_widths, layer_height, phi_bulk, profile_observables, v_avg, y_com


def dem_like(h=10.0, w=0.5, phi0=0.6, top=16.0):
    y = (np.arange(int(top / w)) + 0.5) * w
    return y, np.where(y < h, phi0, 0.0)


def test_layer_height_of_a_step_profile_is_exact():
    y, phi = dem_like(h=10.0)
    assert layer_height(y, phi, [1.0], dy=0.5) == pytest.approx(10.0)


def test_layer_height_interpolates_a_dilute_surface():
    y, phi = dem_like(h=10.0)
    phi[y > 10] = 0.0
    phi[(y > 9.5) & (y < 10)] = 0.2        # last bin below half bulk (0.3)
    # crossing between 9.25 (0.6) and 9.75 (0.2) at 0.3: 9.25 + 0.5 * 0.3 / 0.4
    assert layer_height(y, phi, [1.0], dy=0.5) == pytest.approx(9.25 + 0.5 * 0.3 / 0.4)


def test_layer_height_of_a_model_profile_is_its_top_edge():
    # non-uniform cells from 0 to h = 12 with phi above half everywhere (phi_min ~ 0.45)
    edges = 12 * (1 - np.cos(np.linspace(0, np.pi / 2, 41)))
    y = 0.5 * (edges[1:] + edges[:-1])
    phi = 0.58 - 0.1 * (y / 12) ** 4
    assert layer_height(y, phi, [2.0, 1.5, 1.0], dy=np.diff(edges)) == pytest.approx(12.0)


def test_bulk_band_and_phi_bulk_leave_out_base_and_surface():
    assert bulk_band([2.0, 1.5, 1.0], 20.0) == 4.0
    assert bulk_band([3.0, 2.0, 1.0], 16.0) == 4.0           # capped at h / 4
    y, phi = dem_like(h=12.0)
    phi[y < 2] = 0.7                                         # base layering
    phi[(y > 10) & (y < 12)] = 0.4                           # dilute surface
    assert phi_bulk(y, phi, 12.0, 2.0, dy=0.5) == pytest.approx(0.6)


def test_y_com_and_v_avg_analytic():
    y, phi = dem_like(h=10.0)
    f_low = np.where(y < 5, 1.0, 0.0)
    assert y_com(y, phi * f_low, dy=0.5) == pytest.approx(2.5)
    assert y_com(y, phi * (1 - f_low), dy=0.5) == pytest.approx(7.5)
    # v = y^2 on a uniform layer: mass average int y^2 dy / h over [0, 10] (midpoint rule)
    v = y ** 2
    inside = y < 10
    assert v_avg(y, phi, v, dy=0.5) == pytest.approx(np.mean(y[inside] ** 2))


def test_profile_observables_columns():
    y, phi = dem_like(h=10.0)
    out = profile_observables(y, phi, 0.1 * y, {"L": np.where(y < 5, 1.0, 0.0), "S": np.where(y < 5, 0.0, 1.0)},
                              [1.0, 1.0], dy=0.5)
    assert set(out) == {"h", "v_avg", "phi_avg", "y_com_L", "y_com_S"}
    assert out["h"] == pytest.approx(10.0) and out["phi_avg"] == pytest.approx(0.6)
    assert out["y_com_L"] == pytest.approx(2.5) and out["v_avg"] == pytest.approx(0.5)


def test_cell_widths_of_uniform_centres():
    np.testing.assert_allclose(cell_widths(np.array([0.25, 0.75, 1.25])), 0.5)
