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
