"""lammps_inputs with Debian's LAMMPS for real: restitution, a tiny chute, kill and resume."""

import io
import json
import os
import signal
import subprocess
import sys
import time
import types

import numpy as np
import pytest
import yaml

import scene
import lammps_inputs as li
from scene.dump import dump_files, read_frame
from scene.solids import sphere_volume

pytestmark = pytest.mark.lammps

TERNARY = [{"name": "L", "d": 1.5, "fraction": 1 / 3}, {"name": "M", "d": 1.25, "fraction": 1 / 3},
           {"name": "S", "d": 1.0, "fraction": 1 / 3}]


def tiny_chute(t_end, restart_interval, **extra):
    """A 6 x 6 base, 5 deep ternary chute (~120 flowing spheres + ~35 base) at 30 degrees.

    30, not 26: since the layer is settled before the tilt (issue #11.6) this thin layer
    started from rest at 26 degrees and arrested again (v_x 0.06-0.075 at t = 0.5-1, 0.05 at
    t = 2); the unsettled start of before kept it accelerating."""
    data = {"name": "tiny", "theta": 30, "depth": 5, "t_end": t_end, "species": TERNARY,
            "dem": {"small": {"base": [6, 6], "depth": 5, "t_end": t_end, "start_shear": 0.0},   # from rest
                    "sampling": {"dump_interval": 0.5, "restart_interval": restart_interval, "thermo_interval": 0.1},
                    "settle": {"max_time": 40}}}
    data.update(extra)
    return scene.load_scene(data).at_variant("small")


def _gaps(fr, box):
    """Gap |x_i - x_j| - r_i - r_j of every pair in a frame (periodic in x and z; inf on the diagonal)."""
    pos = np.column_stack([fr["x"], fr["y"], fr["z"]])
    delta = pos[:, None, :] - pos[None, :, :]
    for k, length in ((0, box[0]), (2, box[2])):
        delta[..., k] -= length * np.round(delta[..., k] / length)
    gap = np.sqrt((delta ** 2).sum(-1)) - (fr["radius"][:, None] + fr["radius"][None, :])
    np.fill_diagonal(gap, np.inf)
    return gap


def max_overlap(fr, box):
    """Largest overlap r_i + r_j - |x_i - x_j| of any pair in a frame (periodic in x and z)."""
    return float(-_gaps(fr, box).min())


def test_head_on_restitution_every_pair_of_a_321_mixture(tmp_path):
    sc = scene.load_scene({"name": "t321", "theta": 25, "depth": 10, "t_end": 10,
                           "species": [{"name": "L", "d": 3, "fraction": 1 / 3}, {"name": "M", "d": 2, "fraction": 1 / 3},
                                       {"name": "S", "d": 1, "fraction": 1 / 3}],
                           "dem": {"small": {"base": [12, 12]}}})
    e = li.measure_restitution(sc, tmp_path)
    print("restitution per pair:", json.dumps(e))
    # 6 flowing pairs and the 3 pairs with the frozen base
    assert set(e) == {"1-1", "1-2", "1-3", "2-2", "2-3", "3-3", "1-4", "2-4", "3-4"}
    for pair, value in e.items():
        assert value == pytest.approx(0.88, abs=0.005), pair


@pytest.fixture(scope="module")
def tiny_run(tiny_lammps_run):
    """The session's tiny LAMMPS run (conftest: tiny_chute(t_end=2.0, restart_interval=0.5),
    seed 1, run once): its scene, its deck's step counts (dem.json), the run and its folder."""
    meta = li.read_meta(tiny_lammps_run.run)
    info = types.SimpleNamespace(end_step=meta["end_step"], dump_steps=meta["dump"]["interval_steps"])
    res = types.SimpleNamespace(complete=meta["complete"])
    return tiny_lammps_run.scene, info, res, tiny_lammps_run.run


def test_tiny_chute_tilts_flows_and_keeps_its_atoms(tiny_run):
    sc, info, res, work = tiny_run
    meta = li.read_meta(work)
    assert res.complete and meta["complete"] is True
    frames = dump_files(work)
    steps = [s for s, _ in frames]
    assert steps[0] == 0 and steps[-1] == info.end_step          # the frame at the tilt and the last
    assert np.all(np.diff(steps) == info.dump_steps)
    n_total = meta["n_atoms"]["flowing"] + meta["n_atoms"]["base"]
    vx = []
    for _, path in frames:
        fr = read_frame(path)
        assert len(fr["id"]) == n_total                          # no atom lost
        flow = fr["type"] != meta["base_type"]
        assert flow.sum() == meta["n_atoms"]["flowing"]
        vx.append(fr["vx"][flow].mean())
        # nobody sinks into the base; a sphere may nestle in a hole of the base, and on a base
        # thicker than one layer a few are pinched between two frozen base spheres at the floor
        # (docs/dem.md: 0.01-0.07 d_s, 2-4 contacts per run): overlaps above 0.01 d_s only
        # against the base, none beyond 0.1; between flowing spheres the contacts stay soft
        assert fr["y"][flow].min() > meta["base_surface_y"] - 0.5 * meta["base_d"]
        assert max_overlap(fr, meta["box"]) < 0.1
        assert max_overlap({k: fr[k][flow] for k in ("x", "y", "z", "radius")}, meta["box"]) < 0.01
    vx = np.array(vx)
    print("mean downhill velocity per frame:", np.round(vx, 4))
    assert abs(vx[0]) < 0.02 and vx[-1] > 0.1 and np.all(np.diff(vx) > 0)
    # frozen base (the default: two layers of spheres of the largest species, d = 1.5): base atoms
    # at rest, the surface near the top of the second layer, each layer at least 60 % of a dense one
    fr = read_frame(frames[-1][1])
    base = fr["type"] == meta["base_type"]
    assert np.all(fr["vx"][base] == 0)
    d_b, layers = meta["base_d"], sc.dem["base_roughness"]["layers"]
    assert (d_b, layers) == (1.5, 2.0)
    assert (layers - 0.2) * d_b < meta["base_surface_y"] < (layers + 0.6) * d_b
    assert meta["n_atoms"]["base"] > 0.6 * 1.1547 * 36 / d_b ** 2 * layers


def test_tiny_chute_fractions_match_scene_within_one_particle(tiny_run):
    sc, info, res, work = tiny_run
    fr = read_frame(dump_files(work)[-1][1])
    meta = li.read_meta(work)
    flow = fr["type"] != meta["base_type"]
    vol = {t: float(np.sum(sphere_volume(2 * fr["radius"][flow & (fr["type"] == t)]))) for t in (1, 2, 3)}
    total = sum(vol.values())
    for s, spec in zip(sc.species, meta["species"]):
        v_one = sphere_volume(s.d)
        assert abs(vol[spec["type"]] / total - s.fraction) <= v_one / total, s.name
        assert np.sum(flow & (fr["type"] == spec["type"])) == spec["count"]


def test_kill_half_way_and_rerun_resumes_from_last_restart(tmp_path):
    sc = tiny_chute(t_end=12.0, restart_interval=1.0)
    scene_file = tmp_path / "tiny.yaml"
    raw = {k: v for k, v in sc.data.items() if k in ("name", "theta", "depth", "t_end", "species", "dem")}
    scene_file.write_text(yaml.safe_dump(raw))
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "lammps_inputs", str(scene_file), "--variant", "small", "--seed", "2",
           "-o", str(out), "--run"]
    log = open(tmp_path / "first.log", "w")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    end_step = None
    try:
        deadline = time.time() + 120
        while time.time() < deadline and proc.poll() is None:
            if end_step is None and (out / "dem.json").is_file():
                end_step = li.read_meta(out)["end_step"]
            done = [s for s in li.restart_files(out) if s > 0] if (out / "restart").is_dir() else []
            if end_step and done and max(done) >= 0.4 * end_step:
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the run ended before it could be killed"
        os.killpg(proc.pid, signal.SIGKILL)                      # the python job and its lmp
    finally:
        proc.wait()
        log.close()
    at_kill = sorted(li.restart_files(out))
    killed_at = at_kill[-1]
    assert 0 < killed_at < end_step
    assert li.read_meta(out)["complete"] is False
    assert not (out / "finished.txt").exists()

    # rerun through the CLI, exactly as the workflow would
    second = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stdout[-2000:] + second.stderr[-2000:]
    resumed = [l for l in second.stdout.splitlines() if "resuming" in l]
    assert resumed, second.stdout[-2000:]
    step = int(resumed[0].split("(step ")[1].split()[0])
    # the newest restart, or the one before it if the kill hit it half written
    assert step in at_kill[-2:] and step > 0
    assert "Loop time" in second.stdout and "Setting up Verlet run" in second.stdout
    loops = [l for l in second.stdout.splitlines() if l.startswith("Loop time")]
    assert len(loops) == 1 and f"for {end_step - step} steps" in loops[0]   # no settling again
    meta = li.read_meta(out)
    assert meta["complete"] is True and meta["base_surface_y"] > 0
    frames = [s for s, _ in dump_files(out)]
    assert frames[0] == 0 and frames[-1] == end_step
    assert np.all(np.diff(frames) == meta["dump"]["interval_steps"])


def test_lammps_failure_raises_its_own_message_and_is_not_complete(tmp_path):
    # a time step three times the collision time: contacts blow up while the base settles
    sc = tiny_chute(t_end=2.0, restart_interval=0.5, dem={
        "small": {"base": [6, 6], "depth": 5, "t_end": 2.0}, "contact": {"collision_steps": 0.3},
        "settle": {"max_time": 40}, "sampling": {"dump_interval": 0.5, "restart_interval": 0.5}})
    li.build_deck(sc, 1, tmp_path)
    with pytest.raises(li.LammpsError) as err:
        li.run_deck(tmp_path, out=io.StringIO())
    assert err.value.lammps_message.startswith("ERROR") and "Lost atoms" in err.value.lammps_message
    meta = li.read_meta(tmp_path)
    assert meta["complete"] is False and "Lost atoms" in meta["error"]
    assert not (tmp_path / "finished.txt").exists()


def test_a_rewritten_deck_keeps_the_finished_run_of_the_same_deck(tiny_lammps_run, tmp_path):
    """The workflow rewrites a deck whenever its scene file is touched (a comment edited, the
    model's settings changed). The same deck keeps its finished run, and the run is reused
    without LAMMPS. A changed deck clears the old run."""
    import shutil

    from lammps_inputs.deck import plan_deck, write_deck

    run = tmp_path / "run"
    shutil.copytree(tiny_lammps_run.run, run)
    frames = [s for s, _ in dump_files(run)]
    deck = (run / "in.chute").read_bytes()
    (run / "in.chute").unlink()                   # Snakemake removes the rule's output first
    sc = tiny_lammps_run.scene
    info = write_deck(plan_deck(sc, 1), run)
    assert info.kept_run
    assert (run / "in.chute").read_bytes() == deck
    assert [s for s, _ in dump_files(run)] == frames and len(frames) > 2
    meta = li.read_meta(run)
    assert meta["complete"] is True and meta["base_surface_y"] > 0
    reused = li.run_deck(run, lmp="/nonexistent/lmp")   # no LAMMPS is started for it
    assert reused.complete and reused.wall_seconds == 0.0 and reused.loops == ()

    longer = yaml.safe_load(tiny_lammps_run.scene_file.read_text())
    longer["dem"]["small"]["t_end"] = 3.0
    changed = scene.load_scene(longer).at_variant("small")
    info = write_deck(plan_deck(changed, 1), run)
    assert not info.kept_run
    assert dump_files(run) == [] and not (run / "finished.txt").exists()
    assert li.read_meta(run)["complete"] is False
    assert not (run / ".deck").exists()
