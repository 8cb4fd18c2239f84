"""The parameter-set file format: what the calibration writes, every scene reads back; bad files refused."""

import pytest

from scene import PARAMETER_NAMES, SceneError, load_parameter_set
from scene.parameter_sets import (FITTED_PARAMETERS, PAPER_PARAMETERS, parameter_set_document,
                                  read_parameter_set_file, write_parameter_set)


def test_written_set_reads_back_with_its_values(tmp_path):
    base = load_parameter_set("calibrated", "test").values
    values = {**{k: base[k] for k in PARAMETER_NAMES}, "mu_s": 0.371, "c": 2.5}
    path = tmp_path / "refit.yaml"
    write_parameter_set(path, parameter_set_document("refit", values, "a test fit", fit={"angles_used": [21.0]}),
                        header="line one\nline two")
    assert path.read_text().startswith("# line one\n# line two\nname: refit\n")
    pset = load_parameter_set(str(path), "test")
    assert pset.name == "refit" and pset.calibrated and pset.provenance == "a test fit"
    assert pset.values["mu_s"] == 0.371 and pset.values["c"] == 2.5 and pset.values["chi_phi"] == 0.0
    assert read_parameter_set_file(path)["fit"] == {"angles_used": [21.0]}
    assert not list(tmp_path.glob(".*tmp*"))                     # written through a temporary file


def test_a_set_read_again_after_a_change_gives_the_new_values_and_a_copy_each_time(tmp_path):
    base = load_parameter_set("calibrated", "test").values
    values = {k: base[k] for k in PARAMETER_NAMES}
    path = tmp_path / "set.yaml"
    write_parameter_set(path, parameter_set_document("s", {**values, "mu_s": 0.371}, "first", date="d"))
    first = read_parameter_set_file(path)
    first["values"]["mu_s"] = -1.0                               # the caller's copy, not the cache's
    assert read_parameter_set_file(path)["values"]["mu_s"] == 0.371
    size = path.stat().st_size
    # rewritten in place at once: the same size (and, on a coarse clock, the same mtime), another value
    path.write_text(path.read_text().replace("mu_s: 0.371", "mu_s: 0.372"))
    assert path.stat().st_size == size
    assert read_parameter_set_file(path)["values"]["mu_s"] == 0.372
    path.write_text("values: [1, 2\n")                            # a broken file is refused, not served from memory
    with pytest.raises(SceneError, match="not valid YAML"):
        read_parameter_set_file(path)


def test_paper_and_fitted_names_split_the_parameters():
    assert set(PAPER_PARAMETERS) | set(FITTED_PARAMETERS) == set(PARAMETER_NAMES)
    assert not set(PAPER_PARAMETERS) & set(FITTED_PARAMETERS)
    assert FITTED_PARAMETERS == ("mu_s", "mu_m", "I0", "phi_max", "beta", "a", "c")


@pytest.mark.parametrize("text, field, words", [
    ("name: x\nvalues: {mu_s: [1\n", "<file>", "not valid YAML"),
    ("- 1\n- 2\n", "<top>", "must be a mapping"),
    ("name: x\ncalibrated: true\nprovenance: p\nvalues: {mu_s: 0.3}\n", "values", "lacks mu_m"),
    ("name: x\nvalus: {}\n", "valus", "unknown field"),
])
def test_bad_files_are_refused_naming_the_field(tmp_path, text, field, words):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SceneError) as info:
        load_parameter_set(str(path), "scene.yaml")
    assert info.value.origin == str(path) and info.value.field == field and words in info.value.reason


def test_a_value_that_is_no_number_is_refused(tmp_path):
    values = {k: 1.0 for k in PARAMETER_NAMES}
    values["beta"] = "steep"
    with pytest.raises(SceneError, match=r"values.beta: must be a finite number, got 'steep'"):
        write_parameter_set(tmp_path / "p.yaml", {"name": "p", "calibrated": False, "provenance": "x",
                                                  "values": values})
    assert not (tmp_path / "p.yaml").exists()


# ----------------------------------------------------------------------------------------
# scripts/parameter_set_effect.py: a new set's effect on finished DEM comparisons
# ----------------------------------------------------------------------------------------
def _effect(*args):
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    return subprocess.run([sys.executable, str(root / "scripts" / "parameter_set_effect.py"), *map(str, args)],
                          cwd=root, capture_output=True, text=True)


def test_parameter_set_effect_compares_both_sets_on_the_completed_seeds(tmp_path, run_scene_file, make_dem_run):
    """Two sets against the same binned DEM: the rows differ only where the sets do (the same
    set twice gives equal errors), and an unfinished seed is left out and named."""
    import pandas as pd

    from scene import load_scene, write_scene
    from scene.parameter_sets import PARAMETER_DIR

    case = tmp_path / "tiny-run.small"
    write_scene(load_scene(run_scene_file).at_variant("small"), case / "scene.yaml")
    make_dem_run(case / "dem" / "seed1")
    (case / "dem" / "seed2").mkdir()           # started, never finished: no end marker
    calibrated, default = PARAMETER_DIR / "calibrated.yaml", PARAMETER_DIR / "default.yaml"
    out = _effect("--before", default, "--after", calibrated, "--csv", tmp_path / "e.csv", case)
    assert out.returncode == 0, out.stderr
    rows = pd.read_csv(tmp_path / "e.csv").set_index("set")
    assert list(rows.index) == ["before", "after"] and (rows["seeds"] == 1).all()
    assert rows["v_avg_sd_rel"].isna().all()                  # one seed: no spread to show
    assert (rows["seeds_left_out"] == "seed2").all()
    assert rows["mu_m"].tolist() == [load_scene(run_scene_file).with_parameter_set(p).params["mu_m"]
                                     for p in (default, calibrated)]
    assert rows["v_avg_rel"].notna().all() and rows.loc["before", "v_avg_rel"] != rows.loc["after", "v_avg_rel"]
    same = _effect("--before", calibrated, "--after", calibrated, "--csv", tmp_path / "s.csv", case)
    twice = pd.read_csv(tmp_path / "s.csv")
    assert twice.loc[0, "v_avg_rel"] == twice.loc[1, "v_avg_rel"] and twice.loc[0, "h_rel"] == twice.loc[1, "h_rel"]


def test_parameter_set_effect_refuses_bad_input_in_one_line(tmp_path):
    from scene.parameter_sets import PARAMETER_DIR

    calibrated = PARAMETER_DIR / "calibrated.yaml"
    (tmp_path / "empty" / "dem" / "seed1").mkdir(parents=True)
    (tmp_path / "empty" / "scene.yaml").write_text("name: x\n")
    for args, start in [(("--before", tmp_path / "nope.yaml", "--after", calibrated, tmp_path), "--before"),
                        (("--before", calibrated, "--after", calibrated, tmp_path / "nowhere"), "scene.yaml"),
                        (("--before", calibrated, "--after", calibrated, tmp_path / "empty"), "seed*/finished.txt")]:
        out = _effect(*args)
        assert out.returncode == 2 and "Traceback" not in out.stderr
        assert len(out.stderr.strip().splitlines()) == 1 and f": {start}: " in out.stderr
