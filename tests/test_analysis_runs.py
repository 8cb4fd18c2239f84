"""Analysis trusts no DEM run blindly: each kind of damage is refused (exit 2, one line naming the
file, the field and the reason, no output written), or skipped on request and recorded."""

import json

import numpy as np
import pandas as pd
import pytest

from analysis.__main__ import main
from analysis.dem.synthetic import format_frame, write_dump
from scene.dump import read_frame


def analyse(runs, out, scene=None, extra=()):
    args = ["dem", *map(str, runs), "-o", str(out), "--no-spanwise", *extra]
    if scene is not None:
        args += ["--scene", str(scene), "--variant", "small"]
    return main(args)


def refused(capsys, runs, out, scene=None, extra=()):
    """Exit code 2, one stderr line, and no output directory: the message."""
    assert analyse(runs, out, scene, extra) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert not out.exists()
    return err


def edit_meta(run, **changes):
    meta = json.loads((run / "dem.json").read_text())
    for key, value in changes.items():
        if value is None:
            meta.pop(key)
        else:
            meta[key] = value
    (run / "dem.json").write_text(json.dumps(meta))


def test_a_good_run_is_analysed_with_the_scene(make_dem_run, run_scene_file, tmp_path):
    run = make_dem_run(tmp_path / "run")
    assert analyse([run], tmp_path / "out", run_scene_file) == 0
    ts = pd.read_csv(tmp_path / "out" / "timeseries.csv")
    np.testing.assert_allclose(ts["t"], [0, 10, 20, 30, 40])
    np.testing.assert_allclose(ts["y_com_L"], 1.0)            # lattice planes 0.5, 1.5 above the base
    np.testing.assert_allclose(ts["solid_depth"], 4 * np.pi / 6, rtol=1e-12)
    meta = json.loads((tmp_path / "out" / "dem_analysis.json").read_text())
    assert meta["skipped_runs"] == [] and meta["frames"] == 5


@pytest.mark.parametrize("change, field, words", [
    ({"complete": False, "error": "ERROR: Lost atoms"}, "complete", "did not finish (ERROR: Lost atoms)"),
    ({"complete": None}, "complete", "missing"),
    ({"end_step": None}, "end_step", "missing"),
])
def test_unfinished_run_is_refused(make_dem_run, tmp_path, capsys, change, field, words):
    run = make_dem_run(tmp_path / "run")
    edit_meta(run, **change)
    err = refused(capsys, [run], tmp_path / "out")
    assert f"{run / 'dem.json'}: {field}: " in err and words in err


@pytest.mark.parametrize("settle, field, words", [
    ({"settled": False, "settle_ke_per_particle": 0.45, "lowest_flowing_y": 0.2}, "settle.settled",
     "false: run was tilted before its layer settled (mean kinetic energy per flowing sphere 0.45"),
    ({"settled": True, "settle_ke_per_particle": 1e-5, "lowest_flowing_y": -0.48}, "settle.lowest_flowing_y",
     "-0.48: a flowing sphere of run sank into the base"),
])
def test_run_tilted_before_it_settled_is_refused(make_dem_run, tmp_path, capsys, settle, field, words):
    run = make_dem_run(tmp_path / "run")
    edit_meta(run, settle=settle)
    err = refused(capsys, [run], tmp_path / "out")
    assert f"{run / 'dem.json'}: {field}: " in err and words in err
    assert err.count("\n") <= 1


def test_run_without_the_lammps_end_marker_is_refused(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    (run / "finished.txt").unlink()
    err = refused(capsys, [run], tmp_path / "out")
    assert f"{run / 'finished.txt'}: finished.txt: missing: LAMMPS did not mark the run finished" in err
    (run / "finished.txt").write_text("finished step 3000 time 30\n")
    err = refused(capsys, [run], tmp_path / "out")
    assert "finished.txt: step: 3000, but the deck's last step is 4000" in err


def test_missing_middle_dump_is_a_gap(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    (run / "dump" / "flow.2000.gz").unlink()
    err = refused(capsys, [run], tmp_path / "out")
    assert f"{run / 'dump'}: timestep 2000: dump missing: a gap in the frame sequence" in err


def test_run_cut_short_is_refused(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    for step in (3000, 4000):
        (run / "dump" / f"flow.{step}.gz").unlink()
    err = refused(capsys, [run], tmp_path / "out")
    assert "timestep 3000: dump missing (and 1 more): the run ends early" in err


def test_zero_byte_dump_is_refused(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    (run / "dump" / "flow.2000.gz").write_bytes(b"")
    err = refused(capsys, [run], tmp_path / "out")
    assert f"{run / 'dump' / 'flow.2000.gz'}: timestep 2000: empty file (0 bytes)" in err


def test_plain_and_gzipped_dump_of_one_step_is_a_duplicate(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    frame = read_frame(run / "dump" / "flow.2000.gz")
    atoms = {c: frame[c] for c in frame.columns}
    write_dump(run / "dump" / "flow.2000", [format_frame(2000, frame.box, atoms)])
    err = refused(capsys, [run], tmp_path / "out")
    assert "timestep 2000: duplicate frame" in err and "flow.2000" in err


def test_frame_off_the_dump_interval_is_refused(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    (run / "dump" / "flow.2000.gz").rename(run / "dump" / "flow.2500.gz")
    err = refused(capsys, [run], tmp_path / "out")
    assert "flow.2500.gz: timestep 2500: not a dump step of the deck (every 1000 steps" in err


def rewrite_frame(path, keep=None, timestep=None):
    frame = read_frame(path)
    keep = np.ones(frame.n_atoms, bool) if keep is None else keep(frame)
    atoms = {c: frame[c][keep] for c in frame.columns}
    write_dump(path, [format_frame(frame.timestep if timestep is None else timestep, frame.box, atoms)])


def test_frame_missing_a_flowing_atom_is_refused(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    path = run / "dump" / "flow.3000.gz"
    rewrite_frame(path, keep=lambda fr: np.arange(fr.n_atoms) != 5)      # atom 6 is an L sphere
    err = refused(capsys, [run], tmp_path / "out")
    assert f"{path}: timestep 3000, atoms of type 1: 31 in the frame, 32 in the deck (species L" in err
    assert "atom set differs from the deck's" in err


def test_frame_whose_timestep_is_not_its_name_is_refused(make_dem_run, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    rewrite_frame(run / "dump" / "flow.3000.gz", timestep=2000)
    err = refused(capsys, [run], tmp_path / "out")
    assert "flow.3000.gz: TIMESTEP: 2000 but the file name says 3000" in err


def test_seeds_of_different_decks_are_refused(make_dem_run, tmp_path, capsys):
    first = make_dem_run(tmp_path / "s1", seed=1)
    other = make_dem_run(tmp_path / "s2", seed=2, theta=27.0)
    err = refused(capsys, [first, other], tmp_path / "out")
    assert f"{other / 'dem.json'}: theta: 27.0 but 25.0 in {first / 'dem.json'}: not seeds of one deck" in err
    again = make_dem_run(tmp_path / "s1-copy", seed=1)
    err = refused(capsys, [first, again], tmp_path / "out")
    assert "seed: 1 is also the seed of" in err


@pytest.mark.parametrize("change, field", [
    ({"theta": 27.0}, "theta"),
    ({"scene": "another"}, "scene"),
    ({"contact": {"kn": 2e4, "kt_over_kn": 2 / 7, "friction": 0.5, "restitution": 0.88, "collision_steps": 50}},
     "contact.kn"),
])
def test_run_of_another_scene_is_refused(make_dem_run, run_scene_file, tmp_path, capsys, change, field):
    run = make_dem_run(tmp_path / "run", **change)
    err = refused(capsys, [run], tmp_path / "out", scene=run_scene_file)
    assert f"{run / 'dem.json'}: {field}: " in err and "the run's deck is not this scene's" in err


def test_run_of_another_variant_names_the_variant(make_dem_run, run_scene_file, tmp_path, capsys):
    run = make_dem_run(tmp_path / "run")
    assert main(["dem", str(run), "--scene", str(run_scene_file), "-o", str(tmp_path / "out")]) == 2   # no --variant
    err = capsys.readouterr().err
    assert f"{run / 'dem.json'}: variant: 'small' but the scene (tiny-run) is taken at None" in err
    assert not (tmp_path / "out").exists()


def test_skip_damaged_leaves_the_run_out_and_says_so(make_dem_run, run_scene_file, tmp_path, capsys):
    good = make_dem_run(tmp_path / "s1", seed=1)
    bad = make_dem_run(tmp_path / "s2", seed=2)
    rewrite_frame(bad / "dump" / "flow.1000.gz", keep=lambda fr: np.arange(fr.n_atoms) != 40)
    assert analyse([good, bad], tmp_path / "out", run_scene_file, ["--skip-damaged"]) == 0
    assert "warning: skipped damaged run" in capsys.readouterr().err
    meta = json.loads((tmp_path / "out" / "dem_analysis.json").read_text())
    assert meta["seeds"] == [1] and meta["runs"] == [str(good)]
    assert len(meta["skipped_runs"]) == 1 and meta["skipped_runs"][0]["run"] == str(bad)
    assert "atoms of type 2: 31 in the frame, 32 in the deck" in meta["skipped_runs"][0]["reason"]
    # the table is the good seed's alone
    assert analyse([good], tmp_path / "alone", run_scene_file) == 0
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "out" / "timeseries.csv"),
                                  pd.read_csv(tmp_path / "alone" / "timeseries.csv"))
    # nothing usable: refused all the same
    edit_meta(good, complete=False)
    err = refused(capsys, [good, bad], tmp_path / "none", run_scene_file, ["--skip-damaged"])
    assert "runs: no usable run" in err and "complete: false" in err


def test_sunk_into_base_limit_follows_the_hollows_of_coarser_bases(make_dem_run, tmp_path, capsys):
    """A unit sphere resting in a square hollow of touching base spheres is not inside the base:
    the limit lies SUNK_MARGIN below that rest height (0.21 above a d_s base's surface, 0.09
    below a 1.5-d base's, 0.5 below a 2-d base's); a run at -0.3 on a 1.5-d base passes,
    the same on a d_s base is refused."""
    import math

    from analysis.dem import tables as dem
    from analysis.dem.runs import SUNK_MARGIN, check_settled, sunk_into_base_limit

    assert sunk_into_base_limit(1.0, 1.0) == pytest.approx(math.sqrt(0.5) - 0.5 - SUNK_MARGIN)
    assert sunk_into_base_limit(1.0, 1.0) == pytest.approx(-0.243, abs=1e-3)
    assert sunk_into_base_limit(2.0, 1.0) == pytest.approx(-0.5 - SUNK_MARGIN)
    # touching square hollow: centre distance (D + d)/2 from four base centres D apart
    D, d = 1.5, 1.0
    height = sunk_into_base_limit(D, d) + SUNK_MARGIN + D / 2
    assert math.hypot(height, D / math.sqrt(2)) == pytest.approx((D + d) / 2)
    # a unit sphere passes the hollow of d = 3 spheres (d < (sqrt 2 - 1) D) and rests on the
    # deck's floor at the top layer's centre height: 1 d_s below the surface (tern-3-lnb's base)
    assert sunk_into_base_limit(3.0, 1.0) == pytest.approx(-1.0 - SUNK_MARGIN)
    # beyond D = 2 d the floor holds a sphere above its four-sphere rest (D = 2.2: -0.6 against -0.73)
    assert sunk_into_base_limit(2.2, 1.0) == pytest.approx(-0.6 - SUNK_MARGIN)
    settle = {"settled": True, "settle_ke_per_particle": 1e-5, "lowest_flowing_y": -0.3}
    coarse = make_dem_run(tmp_path / "coarse", base_d=1.5, settle=settle)
    check_settled(dem.RunInfo.read(coarse))                    # resting in a hollow: accepted
    fine = make_dem_run(tmp_path / "fine", base_d=1.0, settle=settle)
    err = refused(capsys, [fine], tmp_path / "out")
    assert "settle.lowest_flowing_y: -0.3: a flowing sphere of fine sank into the base" in err
