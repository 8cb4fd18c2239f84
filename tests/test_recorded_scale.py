"""Recorded DEM scale studies (analysis.verdicts.recorded, scripts/record_scale_study.py): the
set-up digest they are tied to, the record's round trip into the verdicts' set-up rows, and the
refusals (a damaged record, a folder that is not a record, a study that did not run)."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import scene
from analysis.verdicts.recorded import (RECORD_KIND, STUDY_FACTS, STUDY_TABLE, read_record, recorded_studies,
                                        write_record)
from analysis.verdicts.setup import MEASURED, setup_effects

ROOT = Path(__file__).resolve().parents[1]
SNB = ROOT / "config" / "scenes" / "tern-2-snb.yaml"


def snb_small():
    return scene.load_case(SNB, "tern-2-snb").at_variant("small")


def study_table(effect_v_avg=-0.12, noise_v_avg=0.03):
    """A scale study's table as analysis.accuracy.study.small_scale_terms writes it."""
    rows = []
    for term, variant in (("box", "larger box (16 x 16 d_s)"), ("depth", "paper depth (28 d_s)")):
        for obs, unit, effect, noise in (("v_avg", "relative", effect_v_avg, noise_v_avg),
                                         ("y_com_L", "d_s", 0.05, 0.2)):
            rows.append({"term": term, "variant": variant, "baseline": "small (reference)", "observable": obs,
                         "unit": unit, "t_compared": 150.0, "note": "", "value": abs(effect), "effect": effect,
                         "noise": noise, "seeds_variant": 3, "seeds_baseline": 3,
                         "resolved": abs(effect) > 2 * noise})
    return pd.DataFrame(rows)


def test_setup_digest_changes_with_the_set_up_and_not_with_length_seeds_or_model():
    sc = snb_small()
    digest = sc.setup_digest()
    assert re.fullmatch(r"[0-9a-f]{16}", digest)
    assert scene.setup_digest_of(sc.to_dict()) == digest          # from a run's written scene.yaml too
    same = [sc.with_changes(t_end=sc.t_end / 2),
            sc.with_changes(dem={**sc.dem, "seeds": [7, 8]}),
            sc.with_changes(model={**sc.model, "velocity": "solve", "segregation_force": "yennemadi",
                                   "numerics": {**sc.model["numerics"], "cells": 64}})]
    for other in same:
        assert other.setup_digest() == digest
    changed = [sc.with_changes(depth=sc.depth + 2), sc.with_changes(theta=sc.theta_deg + 1),
               sc.with_changes(dem={**sc.dem, "base": [16, 16]}),
               sc.with_changes(dem={**sc.dem, "start_shear": 0.0}),
               sc.with_changes(dem={**sc.dem, "base_roughness": {"d": 1.0, "layers": 1.0}})]
    digests = {other.setup_digest() for other in changed}
    assert digest not in digests and len(digests) == len(changed)
    model_only = scene.load_scene(ROOT / "config" / "scenes" / "lift.yaml", case="lift-r2-on")
    with pytest.raises(scene.SceneError, match="dem: a model-only scene has no DEM set-up"):
        model_only.setup_digest()


def test_a_record_keeps_the_study_and_applies_only_to_its_own_set_up(tmp_path):
    table = tmp_path / "small_scale.csv"
    study_table().to_csv(table, index=False)
    digest = snb_small().setup_digest()
    folder = write_record(table, "tern-2-snb.small", digest, tmp_path / "records", measured="2026-12-24",
                          commit="0123456789abcdef", command="snakemake --configfile ...", cpu_minutes=41.26)
    kept, facts = read_record(folder)
    assert facts["setup_digest"] == digest and facts["seeds"] == 3 and facts["t_end"] == 150.0
    assert facts["cpu_minutes"] == 41.3
    assert (kept["effect"].to_numpy() == study_table()["effect"].to_numpy()).all()
    assert set(kept["note"]) == {"recorded study: 2026-12-24, commit 0123456, 3 seeds a side"}
    assert (folder / scene.MANIFEST).is_file()

    applies, skipped = recorded_studies(tmp_path / "records", {"tern-2-snb.small": digest, "tern-1.5.small": "x"})
    assert applies == {"tern-2-snb.small": str(folder / STUDY_TABLE)} and skipped == {}
    applies, skipped = recorded_studies(tmp_path / "records", {"tern-2-snb.small": "0" * 16})
    assert applies == {} and "measured on another DEM set-up" in skipped["tern-2-snb.small"]
    assert recorded_studies(tmp_path / "none", {"tern-2-snb.small": digest}) == ({}, {})

    # the verdicts' set-up rows from the record: measured on the case, in its units, the note kept
    effects = setup_effects("tern-2-snb.small", ["v_avg", "y_com_L"], {"v_avg": 2.0, "y_com_L": 1.0},
                            scale_terms={"tern-2-snb.small": pd.read_csv(applies_path(tmp_path, digest))})
    box_v = next(e for e in effects if e.term == "small_scale_box" and e.observable == "v_avg")
    assert box_v.effect == pytest.approx(-0.24) and box_v.noise == pytest.approx(0.06)
    assert box_v.resolved and box_v.applies == MEASURED and box_v.limits
    assert "recorded study: 2026-12-24" in box_v.note
    y_com = next(e for e in effects if e.term == "small_scale_depth" and e.observable == "y_com_L")
    assert y_com.effect == pytest.approx(0.05) and not y_com.resolved


def applies_path(tmp_path, digest):
    return recorded_studies(tmp_path / "records", {"tern-2-snb.small": digest})[0]["tern-2-snb.small"]


@pytest.mark.parametrize("damage, field", [
    (lambda f: (f / STUDY_FACTS).unlink(), "file"),
    (lambda f: (f / STUDY_FACTS).write_text("{not json"), "file"),
    (lambda f: (f / STUDY_FACTS).write_text(json.dumps({"case": "tern-2-snb.small"})), "setup_digest"),
    (lambda f: (f / STUDY_TABLE).write_text(
        (f / STUDY_TABLE).read_text().replace("-0.12", "lots", 1)), "effect"),
    (lambda f: (f / STUDY_TABLE).write_text("term,observable\nbox,v_avg\n"), "unit"),
])
def test_a_damaged_record_is_refused_naming_file_and_field(tmp_path, damage, field):
    table = tmp_path / "small_scale.csv"
    study_table().to_csv(table, index=False)
    folder = write_record(table, "tern-2-snb.small", "abc", tmp_path / "records", measured="2026-12-24",
                          commit="-", command="-", cpu_minutes=float("nan"))
    damage(folder)
    with pytest.raises(scene.SceneError) as exc:
        recorded_studies(tmp_path / "records", {"tern-2-snb.small": "abc"})
    assert exc.value.field == field and str(folder) in exc.value.origin


def test_a_record_never_replaces_a_folder_it_did_not_write(tmp_path):
    table = tmp_path / "small_scale.csv"
    study_table().to_csv(table, index=False)
    mine = tmp_path / "records" / "tern-2-snb.small"
    mine.mkdir(parents=True)
    (mine / "notes.txt").write_text("a user's file")
    with pytest.raises(scene.SceneError, match="--out"):
        write_record(table, "tern-2-snb.small", "abc", tmp_path / "records", measured="2026-12-24",
                     commit="-", command="-", cpu_minutes=1.0)
    assert (mine / "notes.txt").read_text() == "a user's file" and not (mine / STUDY_FACTS).exists()
    assert scene.OUTPUT_KINDS[RECORD_KIND]


def run_script(*args):
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "record_scale_study.py"), *map(str, args)],
                          capture_output=True, text=True)


def test_the_record_script_keeps_each_study_of_a_run_and_refuses_a_run_without_one(tmp_path):
    results = tmp_path / "results"
    study = results / "accuracy" / "dem_scale" / "tern-2-snb.small"
    study.mkdir(parents=True)
    study_table().to_csv(study / STUDY_TABLE, index=False)
    bench = results / "benchmarks" / "tern-2-snb.small-box16x16"
    bench.mkdir(parents=True)
    (bench / "dem_run_seed1.tsv").write_text("s\tcpu_time\n100.0\t90.0\n")
    (results / "benchmarks" / "tern-2-snb.small").mkdir()       # the reference's own runs: not the study's
    (results / "benchmarks" / "tern-2-snb.small" / "dem_run_seed1.tsv").write_text("s\tcpu_time\n9\t9000\n")
    proc = run_script(results, "--out", tmp_path / "records", "--command", "snakemake verify")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip() == (f"error: {results / 'tern-2-snb.small' / 'scene.yaml'}: file: missing "
                                   "(did the scale study of tern-2-snb.small run?)")
    assert not (tmp_path / "records").exists()

    scene.write_scene(snb_small(), results / "tern-2-snb.small" / "scene.yaml")
    proc = run_script(results, "--out", tmp_path / "records", "--command", "snakemake verify",
                      "--measured", "2026-12-24")
    assert proc.returncode == 0, proc.stderr
    _, facts = read_record(tmp_path / "records" / "tern-2-snb.small")
    assert facts["setup_digest"] == snb_small().setup_digest()
    assert facts["cpu_minutes"] == 1.5 and facts["command"] == "snakemake verify"

    proc = run_script(tmp_path / "empty", "--command", "x")
    assert proc.returncode == 2 and proc.stderr.startswith("error: ") and "no scale study here" in proc.stderr


def test_the_repository_s_records_apply_to_its_own_scenes():
    """Every record in config/setup_effects/dem_scale/ is whole and was measured on the DEM set-up
    its scene has now: a change of a core scene's set-up must come with a new study (or the
    record's removal), else the default run would silently lose its set-up rows."""
    records = sorted(p for p in (ROOT / "config" / "setup_effects" / "dem_scale").iterdir() if p.is_dir())
    assert records, "no records"
    by_name = {sc.name: (path, sc) for path in sorted((ROOT / "config" / "scenes").glob("*.yaml"))
               for sc in scene.read_scene_file(path)}
    for folder in records:
        table, facts = read_record(folder)
        name, variant = folder.name.rsplit(".", 1)
        path, _ = by_name[name]
        assert facts["setup_digest"] == scene.load_case(path, name, variant).setup_digest(), folder.name
        assert facts["seeds"] >= 3 and set(table["term"]) >= {"box", "depth"}, folder.name
