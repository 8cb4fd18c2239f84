"""The coupled solver: conservation, paper consistency checks, analytic limits, convergence."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from continuum import IntegrationError, ModelError, closures, run
from continuum.grid import stretched_grid
from continuum.system import build_system
from scene import SceneError, load_scene, read_scene_file

ROOT = Path(__file__).resolve().parents[1]


def species(*pairs):
    return [{"name": n, "d": d, "fraction": f} for n, d, f in pairs]


TERN15 = species(("L", 1.5, 1 / 3), ("M", 1.25, 1 / 3), ("S", 1.0, 1 / 3))
TERN2 = species(("L", 2.0, 1 / 3), ("M", 1.5, 1 / 3), ("S", 1.0, 1 / 3))


def scene(sp=TERN15, theta=25, depth=20, t_end=400, cells=32, **model):
    numerics = model.pop("numerics", {})
    # the placeholder set: the peer anchors and the window checks below are made with its rheology
    model.setdefault("parameter_set", "default")
    return load_scene({"name": "t", "species": sp, "theta": theta, "depth": depth, "t_end": t_end,
                       "model": {"numerics": {"cells": cells, **numerics}, **model}})


def ycom(result):
    return result.y_com()


TIGHT = {"rtol": 1e-10, "atol": 1e-13}   # consistency checks compare to solver tolerance


# --- conservation and bounds ------------------------------------------------------------
@pytest.mark.parametrize("init", ["mixed", "snb", "lnb"])
def test_exact_conservation_and_bounds(init):
    sc = load_scene({"name": "t", "species": TERN2, "theta": 25, "depth": 20, "t_end": 600, "init": init,
                     "model": {"numerics": {"cells": 40}}})
    r = run(sc)
    inventory = r.f @ r.widths
    assert np.max(np.abs(r.f.sum(axis=1) - 1)) < 1e-13
    assert np.max(np.abs(inventory - np.array(sc.fractions))) < 1e-13
    assert r.f.min() > -1e-12 and r.f.max() < 1 + 1e-12


def test_no_diffusion_sharp_fronts_stay_bounded():
    # b -> 0: pure segregation, fronts steepen to the grid scale; f must stay in [0, 1]
    # the grid this was measured on (the front reaches the grid scale near the surface, so how
    # much further it gets depends on the surface cells, not on the default grid)
    grid = {"surface_refinement": 4.0, "rtol": 1e-5, "atol": 1e-8}
    r = run(scene(sp=TERN2, b=1e-6, cells=40, t_end=800, numerics=grid))
    # the scheme takes from a cell only what it holds; the implicit integrator adds at most
    # a few times its absolute tolerance (1e-8)
    assert r.f.min() > -1e-7 and r.f.max() < 1 + 1e-7
    with_diffusion = run(scene(sp=TERN2, cells=40, t_end=800, numerics=grid))
    assert ycom(r)[-1, 0] > ycom(with_diffusion)[-1, 0] + 0.2   # sharper, further segregated


# --- paper consistency checks --------------------------------------------------------------
@pytest.mark.parametrize("face_order", [2, 4])
def test_discrete_operator_independent_of_left_out_species(face_order):
    # at one state the right-hand sides of the all-N, LS and LM formulations agree to round-off
    rng = np.random.default_rng(3)
    f = rng.dirichlet(np.ones(3), size=32).T
    v = np.cumsum(rng.random(32)) * 0.1
    rates = {}
    for evolve in (None, ["L", "S"], ["L", "M"]):
        system = build_system(scene(sp=TERN2, evolve=evolve, numerics={"face_order": face_order}))
        dfdt, _ = system.unpack(system.rhs(system.pack(f, v)))
        rates[str(evolve)] = dfdt
    for key in ("['L', 'S']", "['L', 'M']"):
        evolved = [0, 2] if "S" in key else [0, 1]
        np.testing.assert_allclose(rates[key][evolved], rates["None"][evolved], rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(rates["None"].sum(axis=0))) < 1e-16 * 100


def test_binary_solved_for_large_or_small_is_identical():
    sp = species(("L", 2.0, 0.25), ("S", 1.0, 0.75))
    a, b = run(scene(sp=sp, evolve=["L"], numerics=TIGHT)), run(scene(sp=sp, evolve=["S"], numerics=TIGHT))
    assert np.max(np.abs(ycom(a) - ycom(b))) < 1e-7
    assert ycom(a)[-1, 0] > ycom(a)[0, 0] + 0.5   # and it does segregate


def test_ternary_ls_or_lm_pair_is_identical_and_equals_all_species():
    ls, lm, all_n = (run(scene(sp=TERN2, evolve=e, numerics=TIGHT)) for e in (["L", "S"], ["L", "M"], None))
    assert np.max(np.abs(ycom(ls) - ycom(lm))) < 1e-7
    assert np.max(np.abs(ycom(ls) - ycom(all_n))) < 1e-7


@pytest.mark.parametrize("face_order", [2, 4])
def test_quaternary_with_two_equal_sizes_equals_ternary(face_order):
    # (with the fourth-order exchanges too: species of one size share their weights)
    tern = species(("L", 2.0, 0.1), ("M", 1.5, 0.2), ("S", 1.0, 0.7))
    quat = species(("L", 2.0, 0.1), ("Ma", 1.5, 0.05), ("Mb", 1.5, 0.15), ("S", 1.0, 0.7))
    numerics = {**TIGHT, "face_order": face_order}
    t, q = run(scene(sp=tern, numerics=numerics)), run(scene(sp=quat, numerics=numerics))
    f_q = q.f[:, [0, 1, 3]].copy()
    f_q[:, 1] += q.f[:, 2]
    assert np.max(np.abs(f_q - t.f)) < 1e-7
    # the two halves are one material: each keeps the medium profile shape
    np.testing.assert_allclose(q.f[:, 1] / 0.05, q.f[:, 2] / 0.15, rtol=1e-6)


def test_ternary_with_a_trace_species_equals_binary():
    # a species of fraction 0 is refused by the scene (its y_com is undefined); a trace of
    # 1e-9 is the same limit: it leaves the binary alone and stays a trace
    tern = species(("L", 2.0, 0.4), ("M", 1.5, 1e-9), ("S", 1.0, 0.6 - 1e-9))
    binary = species(("L", 2.0, 0.4), ("S", 1.0, 0.6))
    t, b = run(scene(sp=tern, numerics=TIGHT)), run(scene(sp=binary, numerics=TIGHT))
    assert np.max(np.abs(t.f[:, [0, 2]] - b.f)) < 1e-7
    assert 0 < np.max(np.abs(t.f[:, 1])) < 1e-8


# --- analytic limits -----------------------------------------------------------------------
@pytest.mark.parametrize("cells", [40])
def test_monodisperse_layer_reaches_bagnold_profile(cells):
    sp = species(("S", 1.0, 1.0))
    errors = []
    for n in (20, 40):
        sc = scene(sp=sp, depth=20, t_end=3000, cells=n, dilatancy=False, phi_fixed=0.6)
        r = run(sc, t_eval=[3000.0])
        exact = closures.bagnold_velocity(r.y[-1], r.h[-1], sc.theta, sc.params, phi=0.6)
        errors.append(np.max(np.abs(r.v[-1] - exact)) / exact.max())
    assert errors[1] < 2e-3
    assert errors[0] / errors[1] > 2.5       # converges (second order: 4)


def test_prescribed_steady_velocity_is_bagnold_and_solves_no_momentum():
    sp = species(("S", 1.0, 1.0))
    sc = scene(sp=sp, depth=20, t_end=10, cells=40, velocity="steady", dilatancy=False, phi_fixed=0.6)
    system = build_system(sc)
    assert system.n_vars == 1                # species only
    r = run(sc)
    exact = closures.bagnold_velocity(r.y[-1], r.h[-1], sc.theta, sc.params, phi=0.6)
    assert np.max(np.abs(r.v[-1] - exact)) / exact.max() < 2e-3


def test_peer_anchor_converged_centres_of_mass():
    # the peer problem of benchmarks/pdepe_peer.py: h = 25, phi = 0.6 fixed, t = 3000 -> L 17.189, M 11.974, S 8.337
    sc = scene(depth=25, t_end=3000, cells=120, dilatancy=False, phi_fixed=0.6)
    y = ycom(run(sc, t_eval=[0.0, 3000.0]))[-1]
    np.testing.assert_allclose(y, [17.189, 11.974, 8.337], atol=3e-3)


def test_grid_refinement_shows_second_order():
    sc = scene(depth=25, t_end=1500, dilatancy=False, phi_fixed=0.6, numerics={"rtol": 1e-7, "atol": 1e-10})
    y = [ycom(run(sc, grid=stretched_grid(n, 4.0), t_eval=[0.0, 1500.0]))[-1, 0] for n in (20, 40, 80)]
    order = math.log2(abs(y[0] - y[1]) / abs(y[1] - y[2]))
    assert 1.6 < order < 2.6


def test_regularisation_and_phi_bound_do_not_move_bulk_results():
    base = run(scene(t_end=1000))
    tighter = run(scene(t_end=1000, shear_rate_regularisation=1e-6))
    lower_bound = run(scene(t_end=1000, phi_min=0.40))
    assert np.max(np.abs(ycom(base) - ycom(tighter))) < 1e-3
    assert np.max(np.abs(ycom(base) - ycom(lower_bound))) < 0.02
    bulk = (base.xi > 0.2) & (base.xi < 0.8)
    assert np.max(np.abs(base.phi[-1, bulk] - lower_bound.phi[-1, bulk])) < 1e-3


def test_dilatancy_conserves_solid_volume():
    r = run(scene(depth=20, t_end=500))
    solid = r.h * (r.phi * r.widths).sum(axis=1)
    np.testing.assert_allclose(solid, 20 * 0.6, rtol=1e-12)
    assert r.h[-1] > 20.3                    # the sheared layer dilates


# --- paper's qualitative claims ----------------------------------------------------------------
def test_tern_2_comp_medium_species_direction_follows_alpha_m():
    path = ROOT / "config" / "scenes" / "tern-2-comp.yaml"
    moves = {}
    for sc in read_scene_file(path, overrides={"t_end": 1500, "model": {"numerics": {"cells": 32}}}):
        y = ycom(run(sc, t_eval=[0.0, 1500.0]))
        moves[sc.name[-1]] = y[-1, 1] - y[0, 1]
    rise, flat, sink = (moves["a"], moves["d"]), (moves["b"], moves["e"]), (moves["c"], moves["f"])
    assert min(rise) > 0 and max(sink) < 0
    assert max(map(abs, flat)) < 0.5 * min(map(abs, rise + sink))


def test_tern_1_5_medium_profile_has_maximum_below_surface():
    r = run(scene(depth=28, t_end=3000, cells=40), t_eval=[0.0, 3000.0])
    fM = r.f[-1, 1]
    k = int(np.argmax(fM))
    assert 0.3 < r.xi[k] < 0.95 and fM[k] > fM[-1] + 0.05


# --- refusals and failures ----------------------------------------------------------------------
def test_outside_steady_window_stops_before_integrating():
    with pytest.raises(ModelError, match="never starts"):
        run(scene(theta=15))
    with pytest.raises(ModelError, match="accelerates without bound"):
        run(scene(theta=31))
    r = run(scene(theta=31, t_end=50, allow_accelerating=True))
    assert r.v_avg()[-1] > r.v_avg()[len(r.t) // 2] > 0


@pytest.mark.parametrize("field, mapping, message", [
    ("species", {"species": species(("L", 2.0, 0.5), ("S", 1.0, 0.6))}, "sum to 1"),
    ("species[0].d", {"species": species(("L", -2.0, 0.5), ("S", 1.0, 0.5))}, "positive"),
    ("theta", {"theta": 95}, "inclination"),
    ("model.lift.A", {"model": {"lift": {"enabled": True, "B": 0.1}}}, "lift is enabled"),
    ("model.evolve", {"model": {"evolve": ["L"]}}, "N-1"),
])
def test_bad_input_names_the_field(field, mapping, message):
    data = {"name": "t", "species": TERN15, "theta": 25, "depth": 20, "t_end": 10, **mapping}
    with pytest.raises(SceneError, match=message) as err:
        load_scene(data)
    assert err.value.field == field


def test_failed_integration_reports_time_reached(monkeypatch):
    from continuum import system as system_module

    original = system_module.System.rhs

    def poisoned(self, y, frozen=None, return_fields=False, start=None):
        out, fl = original(self, y, frozen, True, start)
        if np.any(np.abs(y) > 0.5) and self.solve_momentum:  # velocity grows past 0.5: poison
            out = out * np.nan
        return (out, fl) if return_fields else out

    monkeypatch.setattr(system_module.System, "rhs", poisoned)
    with pytest.raises(IntegrationError) as err:
        run(scene(t_end=100))
    assert 0 < err.value.t_reached < 100
    assert "integration failed at t =" in str(err.value)


# --- the command ------------------------------------------------------------------------------
def test_command_line_writes_tables_with_overrides(tmp_path):
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "continuum", str(ROOT / "config/scenes/tern-1.5.yaml"), "-o", str(out),
           "--set", "t_end=200", "--set", "model.numerics.cells=24", "--set", "model.mu_s=0.36"]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    ts = pd.read_csv(out / "timeseries.csv")
    prof = pd.read_csv(out / "profiles.csv")
    assert list(ts.columns) == ["t", "h", "v_avg", "phi_avg", "y_com_L", "y_com_M", "y_com_S"]
    assert list(prof.columns) == ["t", "y", "phi", "v", "f_L", "f_M", "f_S"]
    assert ts["t"].iloc[-1] == 200 and sorted(prof["t"].unique()) == [0, 100, 200]
    resolved = (out / "scene.yaml").read_text()
    assert "mu_s: 0.36" in resolved and "overridden:\n  - mu_s" in resolved
    bad = subprocess.run(cmd[:-1] + ["model.mu_s=-1"], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and "mu_s" in bad.stderr


def test_model_of_a_small_dem_case_starts_sheared_as_its_dem():
    # the small DEM variant sets its layer shearing at the tilt (dem.small.start_shear); the
    # model matched to it starts from the same linear profile, the paper-size model from rest
    data = {"name": "t", "species": TERN15, "theta": 25, "depth": 12, "t_end": 400,
            "output": {"profile_times": [0, 400]}, "model": {"parameter_set": "default", "numerics": {"cells": 24}},
            "dem": {"small": {"depth": 12, "t_end": 400, "start_shear": 0.8}}}
    paper = load_scene(data)
    small = paper.at_variant("small")
    assert paper.start_shear == 0.0 and small.start_shear == 0.8
    at_rest, sheared = run(paper), run(small)
    assert np.all(at_rest.v[0] == 0.0)
    assert sheared.v[0] == pytest.approx(0.8 * sheared.xi, abs=1e-12)
    # both approach the same steady flow
    assert sheared.v_avg()[-1] == pytest.approx(at_rest.v_avg()[-1], rel=1e-3)


def test_warm_started_dilatancy_keeps_the_layer_height_of_cold_sweeps(monkeypatch):
    # tern-2-snb's sharp start: a sweep test on h alone (an integral) once passed after an
    # extrapolated sweep far from the fixed point; h came out 0.04 d too high at t = 40 and
    # Newton failed thousands of times. Plain sweeps from the steady phi (no warm start, no
    # acceleration) at a tight tolerance are the reference.
    import dataclasses

    from continuum import solver as solver_module
    from continuum import system as system_module

    sc = read_scene_file(ROOT / "config/scenes/tern-2-snb.yaml", overrides={"t_end": 60})[0]
    build = system_module.build_system

    def with_sweeps(**changes):
        def patched(*args, **kwargs):
            system = build(*args, **kwargs)
            return dataclasses.replace(system, field_model=dataclasses.replace(system.field_model, **changes))
        return patched

    warm = run(sc)
    monkeypatch.setattr(solver_module, "build_system", with_sweeps(sweep_tolerance=1e-7))
    loose = run(sc)
    original_rhs = system_module.System.rhs
    monkeypatch.setattr(system_module.System, "rhs",
                        lambda self, y, frozen=None, return_fields=False, start=None:
                        original_rhs(self, y, frozen, return_fields, None))
    monkeypatch.setattr(solver_module, "build_system",
                        with_sweeps(sweep_tolerance=1e-12, acceleration=False, max_sweeps=200))
    cold = run(sc)
    # within the integration's own tolerance (rtol h, 2.9e-3 d here; the bug gave 0.04): a run
    # that takes another step sequence differs by that much (with the set of 2026-12-15 the
    # loose sweeps took 382 RHS against 422 and ended 9e-4 apart in h), while the same sequence
    # agrees to 1e-6
    bound = sc.model["numerics"]["rtol"] * float(np.max(cold.h))
    for result in (warm, loose):
        assert np.max(np.abs(result.h - cold.h)) < bound
        assert np.max(np.abs(result.y_com() - cold.y_com())) < bound
        assert result.stats["rhs_evaluations"] < 2 * cold.stats["rhs_evaluations"]


def test_cli_overrides_win_over_the_variant(tmp_path):
    """``--variant small`` sets the small run's depth and duration; a ``--set`` on top of it is
    what runs (the user asked for it), not silently the variant's value."""
    from continuum.cli import main

    out = tmp_path / "run"
    assert main(["config/scenes/tern-1.5.yaml", "--variant", "small", "--set", "t_end=40",
                 "--set", "model.numerics.cells=24", "-o", str(out)]) == 0
    ts = pd.read_csv(out / "timeseries.csv")
    small = load_scene("config/scenes/tern-1.5.yaml").at_variant("small")
    assert ts["t"].iloc[-1] == pytest.approx(40.0) and small.t_end != 40
    assert ts["h"].iloc[0] == pytest.approx(small.depth, rel=0.1) and small.depth != load_scene(
        "config/scenes/tern-1.5.yaml").depth


def test_output_states_fields_from_interpolated_starts_are_the_cold_fields():
    """phi and h of the output states, solved from phi interpolated in time between the states
    the integration evaluated, are the fixed point of cold sweeps, to the sweeps' tolerance."""
    import dataclasses

    sc = load_scene({"name": "t", "species": TERN15, "theta": 25, "depth": 12, "t_end": 300,
                     "output": {"timeseries_dt": 10}, "model": {"parameter_set": "default", "numerics": {"cells": 24}}})
    result = run(sc)
    assert result.t.size == 31
    model = build_system(sc).field_model
    cold = dataclasses.replace(model, sweep_tolerance=1e-14, max_sweeps=200, acceleration=False).fields(result.f,
                                                                                                       result.v)
    np.testing.assert_allclose(result.phi, cold["phi_c"], rtol=0, atol=10 * model.sweep_tolerance)
    np.testing.assert_allclose(result.h, cold["h"], rtol=10 * model.sweep_tolerance, atol=0)


@pytest.mark.parametrize("fraction_large", [0.05, 0.95])
def test_n_minus_one_formulation_stays_bounded_and_conserves(fraction_large, monkeypatch):
    """binary-r2's solveL cases (only L evolved, S = 1 - f_L): every species within [0, 1] to
    round-off in every output state, the inventories kept; the integration's own states (BDF's
    error next to f_L = 1, rtol absolute) leave it by far more, and the projection moves y_com
    by less than their own distance from the N-species form."""
    from continuum import solver

    name = f"binary-r2-fL{fraction_large:.2f}-solveL"
    case = next(sc for sc in read_scene_file(ROOT / "config" / "scenes" / "binary-r2.yaml") if sc.name == name)
    result = run(case)
    assert result.f.min() >= -1e-14 and result.f.max() <= 1.0 + 1e-14
    assert result.stats["inventory_drift"] < 1e-13 and result.stats["sum_f_error"] < 1e-13
    assert result.stats["inventory_error"] < 1e-13
    monkeypatch.setattr(solver, "bounded_fractions", lambda f, widths: f)
    raw = run(case)
    assert raw.f.min() < -1e-6 and raw.f.max() > 1.0 + 1e-6          # what the projection takes out
    assert np.abs(result.y_com() - raw.y_com()).max() < 1e-4


def test_n_species_formulation_stays_bounded_to_round_off():
    """tern-2-comp-b (every species evolved): its trace-level states dip below 0 by BDF's
    tolerance (about -5e-9); the output states are within [0, 1] to round-off, inventories kept."""
    case = next(sc for sc in read_scene_file(ROOT / "config" / "scenes" / "tern-2-comp.yaml")
                if sc.name == "tern-2-comp-b")
    result = run(case)
    assert result.f.min() >= -1e-14 and result.f.max() <= 1.0 + 1e-14
    assert result.stats["inventory_error"] < 1e-13 and result.stats["sum_f_error"] < 1e-13


def test_bounded_fractions_projects_only_states_outside_and_keeps_inventories():
    from continuum.solver import bounded_fractions

    widths = np.array([0.1, 0.2, 0.3, 0.4])
    inside = np.array([[[0.2, 0.5, 0.9, 1.0], [0.8, 0.5, 0.1, 0.0]]])
    outside = np.array([[[0.2, 0.5, 1.0 + 3e-5, 1.0 - 1e-6], [0.8, 0.5, -3e-5, 1e-6]]])
    f = bounded_fractions(np.concatenate([inside, outside]), widths)
    assert np.array_equal(f[0], inside[0])                                 # untouched
    assert f[1].min() >= 0.0 and f[1].max() <= 1.0
    np.testing.assert_allclose(f[1] @ widths, outside[0] @ widths, rtol=0, atol=4e-16)
    np.testing.assert_allclose(f[1].sum(axis=0), 1.0, rtol=0, atol=1e-15)
    assert np.abs(f[1] - outside[0]).max() < 1e-4                          # moved by about the excursion
    # three species, two of them negative in one cell
    three = np.array([[[0.5, 1.0 + 2e-6, 0.3], [0.5, -1e-6, 0.3], [0.0, -1e-6, 0.4]]])
    g = bounded_fractions(three, widths[:3])
    assert g.min() >= 0.0 and g.max() <= 1.0
    np.testing.assert_allclose(g[0] @ widths[:3], three[0] @ widths[:3], rtol=0, atol=4e-16)


EXTREME_VALUES = [
    # a coefficient whose segregation velocity, force or diffusivity overflows
    (["model.c=1e-300"], "--set model.c"),
    (["model.lambda1=1e300"], "--set model.lambda1"),
    (["model.b=1e300"], "--set model.b"),
    (["model.b=1e12"], "--set model.b"),                      # ran to t = 2060, then BDF's step underflowed
    (["model.mu_m=1e300"], "--set model.mu_m"),
    (["model.phi_composition=true", "model.chi_phi=1e300"], "--set model.chi_phi"),
    (["model.lift={enabled: true, A: 1e300, B: 1}"], "--set model.lift"),
    # numerics the integration cannot take
    (["model.numerics.atol=1e-300"], "--set model.numerics.atol"),
    (["model.numerics.rtol=1e-300"], "--set model.numerics.rtol"),
    (["model.numerics.max_step=1e-300"], "--set model.numerics.max_step"),
    (["model.numerics.surface_refinement=1e300"], "--set model.numerics.surface_refinement"),
    (["model.shear_rate_regularisation=1e-300"], "--set model.shear_rate_regularisation"),
    (["model.shear_rate_regularisation=1e300"], "--set model.shear_rate_regularisation"),
    (["t_end=1e300"], "--set t_end"),
    (["depth=1e300"], "--set depth"),
]


@pytest.mark.parametrize("sets, field", EXTREME_VALUES, ids=[s[0].split("=")[0] + "=" + s[-1].split("=")[-1]
                                                               for s, _ in EXTREME_VALUES])
def test_an_extreme_value_is_refused_in_one_line_naming_it(tmp_path, sets, field):
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "continuum", str(ROOT / "config" / "scenes" / "tern-1.5.yaml"),
                           "-o", str(out), *[a for s in sets for a in ("--set", s)]],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert lines[0].startswith(f"error: <command line>: {field}"), lines[0]
    assert "out of the range the numerics take" in lines[0], lines[0]
    assert not out.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("override", [{"c": 1e-12}, {"b": 1e6}, {"b": 1e-12}, {"shear_rate_regularisation": 1e-7}])
def test_values_at_the_numerical_range_bounds_run(override):
    result = run(scene(t_end=100, cells=32, **override))
    assert result.stats["t_end"] == 100 and np.all(np.isfinite(result.y_com()))
    assert result.stats["inventory_drift"] < 1e-10            # 7e-12 at c = 1e-12 (rates 1e12 times the usual)


def test_a_start_faster_than_the_integration_takes_names_the_farthest_coefficient(monkeypatch):
    from continuum import ranges

    sc = scene(c=3e-5)                                        # in range; its rates are the fastest here
    ranges.check_numerical_range(sc)
    monkeypatch.setattr(ranges, "RATE_LIMIT", 1e3)            # the default scenes' start: ~4e8
    with pytest.raises(SceneError, match=r"model\.c: 3e-05 makes the model's fastest rate at the start"):
        ranges.check_numerical_range(sc)
