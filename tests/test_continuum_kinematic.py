"""The kinematic mode (``model.velocity: given``): the species transport driven by a tabulated flow.

The coupled model fed back its own flow must give its own segregation (both integrate the same
closures); conservation; no shear, no segregation; bad tables refused before any work.
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pytest
import yaml

from continuum import run
from continuum.cli import main as continuum_main
from scene import SceneError, load_scene, read_given_flow

#: the mixture of config/scenes/tern-1.5.yaml
TERN15 = [{"name": "L", "d": 1.5, "fraction": 1 / 3}, {"name": "M", "d": 1.25, "fraction": 1 / 3},
          {"name": "S", "d": 1.0, "fraction": 1 / 3}]
T_END = 250.0
CELLS = 32


def small_scene(cells=CELLS, t_end=T_END, **model):
    """A 10 d_s tern-1.5 chute at 25 deg, well mixed, output every time unit."""
    numerics = model.pop("numerics", {})
    return load_scene({"name": "k", "species": TERN15, "theta": 25, "depth": 10, "t_end": t_end,
                       "output": {"timeseries_dt": 1.0},
                       "model": {"numerics": {"cells": cells, **numerics}, **model}})


def flow_table(result, every: float) -> pd.DataFrame:
    """A run's own flow at its output times that are multiples of ``every``: the table layout
    (t, y, phi, v, h) at the model's cell centres, with an f column the reader must ignore."""
    blocks = []
    for k in np.flatnonzero(np.isclose(np.mod(result.t + 0.5 * every, every), 0.5 * every)):
        blocks.append(pd.DataFrame({"t": result.t[k], "y": result.y[k], "phi": result.phi[k], "v": result.v[k],
                                    "h": result.h[k], "f_L": result.f[k, 0]}))
    return pd.concat(blocks, ignore_index=True)


@pytest.fixture(scope="module")
def coupled():
    return run(small_scene())


@pytest.fixture(scope="module")
def fed_back(coupled, tmp_path_factory):
    """Kinematic runs on the coupled run's flow, fed every 1 and every 10 time units."""
    folder = tmp_path_factory.mktemp("flow")
    runs = {}
    for every in (1.0, 10.0):
        path = folder / f"flow-{every:g}.csv"
        flow_table(coupled, every).to_csv(path, index=False)
        runs[every] = run(small_scene(velocity="given", given_flow=str(path)))
    return runs


def test_kinematic_fed_back_its_own_flow_gives_the_coupled_segregation(coupled, fed_back):
    """The coupled run's flow, fed back every time unit, gives its y_com of every species within 2e-4 d_s.

    Measured (2026-12-23, 32 cells, rtol 1e-4, t = 0..250, final L-S separation 2.97 d_s): the
    kinematic run differs from the coupled one by 5.1e-5 d_s at most (at t = 2, the start-up,
    where the linear interpolation in time of the accelerating flow errs most; 2.2e-5 after
    t = 20). The coupled run's own error for reference: rtol/10 moves its y_com by 2.4e-5 d_s,
    doubling the cells by 2.7e-3 d_s. The tolerance, 2e-4, is about ten times the solver's time
    error and a tenth of its space error: the two integrate the same closures. Fed every 10 time
    units instead, the difference is 1.4e-2 d_s (the table is what drives the run).
    """
    fine, coarse = fed_back[1.0], fed_back[10.0]
    assert np.array_equal(fine.t, coupled.t)
    error = np.abs(fine.y_com() - coupled.y_com()).max()
    assert error < 2e-4, error
    # the flow itself is the coupled one at the output times (v interpolated to the cells)
    assert np.abs(fine.v - coupled.v).max() < 1e-8
    assert np.abs(fine.phi - coupled.phi).max() < 1e-8
    assert np.abs(fine.h - coupled.h).max() < 1e-8
    coarse_error = np.abs(coarse.y_com() - coupled.y_com()).max()
    assert coarse_error > 2e-3 and coarse_error > 20 * error, (coarse_error, error)
    # the run segregates (the comparison is not one of two unchanged states)
    ycom = coupled.y_com()
    assert ycom[-1, 0] - ycom[-1, 2] > 2.5


def test_kinematic_keeps_every_inventory_and_the_sum(fed_back):
    for result in fed_back.values():
        assert result.stats["inventory_drift"] < 1e-12
        assert result.stats["sum_f_error"] < 1e-12
        assert result.f.min() > -1e-12 and result.f.max() < 1 + 1e-12


def still_table(path, h=10.0, t_end=T_END):
    """A layer at rest (v = 0 everywhere), uniform phi, at t = 0 and t_end."""
    y = (np.arange(20) + 0.5) * h / 20
    pd.concat([pd.DataFrame({"t": t, "y": y, "phi": 0.6, "v": 0.0, "h": h}) for t in (0.0, t_end)]).to_csv(
        path, index=False)
    return path


def test_kinematic_without_shear_no_segregation(tmp_path):
    """With v = 0 the only shear rate is the regularisation eps (``|gd|_eps = sqrt(gd^2 + eps^2)``):
    the segregation mobility ``|gd|_eps/(mu P)`` and the diffusivity ``b |gd|_eps d^2`` both go as eps,
    so f leaves its start only in proportion to eps, and not at all as eps -> 0.

    Measured (32 cells, t = 250): max |f - f0| 6.9e-3, 7.0e-4, 7.0e-5 at eps = 1e-5, 1e-6, 1e-7
    (the top cells, where P -> 0); y_com moves 3.8e-4, 3.8e-5, 3.8e-6 d_s, against 3 d_s of L-S
    separation in the flowing layer.
    """
    path = still_table(tmp_path / "still.csv")
    change = {}
    for eps in (1e-5, 1e-6, 1e-7):
        r = run(small_scene(velocity="given", given_flow=str(path), shear_rate_regularisation=eps))
        assert np.all(r.v == 0.0)
        np.testing.assert_allclose(r.f[0], 1 / 3, rtol=1e-14)
        change[eps] = (np.abs(r.f - r.f[0]).max(), np.abs(r.y_com() - r.y_com()[0]).max())
    assert change[1e-7][0] < 1e-4 and change[1e-7][1] < 1e-5
    # linear in eps: a tenth per decade
    for big, small in ((1e-5, 1e-6), (1e-6, 1e-7)):
        for k in (0, 1):
            assert change[big][k] / change[small][k] == pytest.approx(10.0, rel=0.05)


# --- bad input --------------------------------------------------------------------------------
def write_case(folder, flow_csv: str | None, t_end=100.0, **model):
    """A scene file reading ``flow.csv`` beside it (``flow_csv``: the table's text, None: none written)."""
    if flow_csv is not None:
        (folder / "flow.csv").write_text(flow_csv)
    model = {"velocity": "given", "given_flow": "flow.csv", "numerics": {"cells": 16}, **model}
    path = folder / "scene.yaml"
    path.write_text(yaml.safe_dump({"name": "k", "species": TERN15, "theta": 25, "depth": 10, "t_end": t_end,
                                    "model": model}, sort_keys=False))
    return path


def csv_text(times, columns=("t", "y", "phi", "v", "h"), rows=10, h=10.0):
    lines = [",".join(columns)]
    for t in times:
        for k in range(rows):
            y = (k + 0.5) * h / rows
            values = {"t": t, "y": y, "phi": 0.58, "v": 0.3 * y, "h": h}
            lines.append(",".join(f"{values[c]:g}" for c in columns))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("case", [
    ("missing-v", csv_text([0, 100], ("t", "y", "phi", "h")), {}, "model.given_flow", "lacks the columns ['v']"),
    ("ends-before-t_end", csv_text([0, 25, 50]), {}, "model.given_flow",
     "its times span [0, 50], the run [0, 100] must lie inside them"),
    ("no-table-for-given", None, {"given_flow": None}, "model.given_flow", "velocity: given needs a flow table"),
    ("table-without-given", csv_text([0, 100]), {"velocity": "solve"}, "model.given_flow",
     "read only with velocity: given"),
    ("table-absent", None, {}, "model.given_flow", "does not exist"),
], ids=lambda case: case[0])
def test_kinematic_bad_flow_table_refused_before_any_work(tmp_path, capsys, case):
    _, text, model, field, words = case
    path = write_case(tmp_path, text, **model)
    out = tmp_path / "out"
    rc = continuum_main([str(path), "-o", str(out)])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1, err
    assert f"{path}: {field}: " in lines[0] and words in lines[0], lines[0]
    if "must lie inside" in words or "lacks" in words:
        assert str(tmp_path / "flow.csv") in lines[0]           # the table is named
    assert "Traceback" not in err
    assert not out.exists()


def test_kinematic_flow_table_checks():
    """Each refusal of the reader, naming the field and the reason."""
    def refused(text, t_start=0.0, t_end=100.0):
        with pytest.raises(SceneError) as err:
            read_given_flow("/nonexistent.csv" if text is None else io.StringIO(text), "scene.yaml", t_start, t_end)
        assert err.value.field == "model.given_flow"
        return err.value.reason

    good = csv_text([0, 50, 100])
    assert read_given_flow(io.StringIO(good), "scene.yaml", 0.0, 100.0).t.tolist() == [0, 50, 100]
    assert "h must be finite" in refused(good.replace(",10\n", ",nan\n", 1))
    assert "h must be positive" in refused(good.replace(",10\n", ",-1\n", 1))
    lines = good.splitlines()
    assert "times must increase" in refused("\n".join([lines[0], *lines[11:21], *lines[1:11], *lines[21:]]) + "\n")
    assert "at least 2" in refused(csv_text([0]))
    assert "phi must lie in (0, 1]" in refused(good.replace(",0.58,", ",1.2,", 1))
    assert "phi must lie in (0, 1]" in refused(good.replace(",0.58,", ",0,", 1))
    assert "at least 2 needed" in refused(csv_text([0, 100], rows=1))
    assert "non-numeric" in refused(good.replace(",0.58,", ",lots,", 1))
    assert "the run [10, 200] must lie inside" in refused(good, 10.0, 200.0)
    assert "cannot read" in refused(None)


def test_kinematic_drops_empty_bins_above_the_layer(tmp_path):
    """The DEM writes bins above the surface with no material (empty phi and v): left out per time."""
    text = csv_text([0, 100]) + "".join(f"{t},12.5,,,10\n" for t in (0, 100))
    lines = text.splitlines()
    # rows in the file's time order: the empty bin of t = 0 belongs to its block
    ordered = [lines[0], *lines[1:11], lines[21], *lines[11:21], lines[22]]
    path = tmp_path / "flow.csv"
    path.write_text("\n".join(ordered) + "\n")
    flow = read_given_flow(path, "scene.yaml", 0.0, 100.0)
    assert [y.size for y in flow.y] == [10, 10]
    assert flow.h.tolist() == [10.0, 10.0]


def test_kinematic_command_line_runs_and_names_the_table_an_input(tmp_path, capsys):
    text = csv_text([0, 100])
    path = write_case(tmp_path, text)
    out = tmp_path / "run"
    assert continuum_main([str(path), "-o", str(out)]) == 0, capsys.readouterr().err
    ts = pd.read_csv(out / "timeseries.csv")
    assert np.allclose(ts["h"], 10.0) and ts["t"].iloc[-1] == 100.0
    # the given v at the cells (0.3 y; above the top bin, y = 9.5, its value), not one integrated
    # from a steady profile
    prof = pd.read_csv(out / "profiles.csv")
    assert np.allclose(prof["v"], 0.3 * np.minimum(prof["y"], 9.5), rtol=1e-6)
    assert np.allclose(prof["phi"], 0.58)
    written = yaml.safe_load((out / "scene.yaml").read_text())
    assert written["model"]["velocity"] == "given" and written["model"]["given_flow"] == str(tmp_path / "flow.csv")
    # the flow table is one of the command's inputs: an output folder holding it is refused
    tables = tmp_path / "tables"
    tables.mkdir()
    (tables / "flow.csv").write_text(text)
    path = write_case(tmp_path, None, given_flow="tables/flow.csv")
    capsys.readouterr()
    rc = continuum_main([str(path), "-o", str(tables)])
    err = capsys.readouterr().err
    assert rc == 2 and f"holds the command's input '{tables / 'flow.csv'}'" in err, err
