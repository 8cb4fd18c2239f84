"""Scenes: defaults, validation messages naming file and field, cases, variants, round trip."""

import glob
from pathlib import Path

import pytest

from scene import SceneError, bulk_band, load_scene, parse_overrides, read_scene_document, read_scene_file, write_scene

ROOT = Path(__file__).resolve().parents[1]
BASE = {"name": "t", "species": [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
        "theta": 25, "depth": 20, "t_end": 100}


def test_every_paper_scene_resolves():
    files = sorted(glob.glob(str(ROOT / "config/scenes/*.yaml")))
    figures = {read_scene_file(f)[0].data["figure"] for f in files}
    # every scene of the paper's figures is defined
    assert figures == {"binary-r2", "tern-1.5", "tern-1.5-30", "tern-2", "tern-2-comp", "alpha-M-map", "quat-2",
                       "tern-2-snb", "tern-2-lnb", "tern-3", "tern-3-lnb", "lift", "pair-choice", "reduced-quat"}
    comp = read_scene_file(ROOT / "config/scenes/tern-2-comp.yaml")
    assert [s.name for s in comp] == [f"tern-2-comp-{k}" for k in "abcdef"]
    assert comp[3].fractions == [0.2, 0.1, 0.7]


def test_scene_files_declare_their_overlays_and_comparisons(tmp_path):
    """The overlays and extra comparisons are the file's own fields: the four overlay scenes pair
    their formulations as declared (first drawn as lines), the 3:2:1 DEM scenes ask for the
    composition model; no other file declares either, and no resolved case carries them."""
    docs = {Path(f).stem: read_scene_document(f) for f in sorted(glob.glob(str(ROOT / "config/scenes/*.yaml")))}
    assert {stem for stem, d in docs.items() if d.overlays} == {"binary-r2", "lift", "pair-choice", "reduced-quat"}
    assert {stem for stem, d in docs.items() if d.compare["phi_composition"]} == {"tern-3", "tern-3-lnb"}
    binary = docs["binary-r2"].overlays
    assert [o.name for o in binary] == [f"binary-r2-fL{f}" for f in ("0.05", "0.25", "0.50", "0.75", "0.95")]
    assert binary[0].cases == ("binary-r2-fL0.05-solveL", "binary-r2-fL0.05-solveS")
    assert binary[0].legend == ("solveL", "solveS")
    assert docs["lift"].overlays[1].legend == ("off", "on")                 # strings, not YAML booleans
    names = {sc.name for d in docs.values() for sc in d.scenes}
    assert all(set(o.cases) <= names for d in docs.values() for o in d.overlays)
    assert all("overlays" not in sc.to_dict() and "compare" not in sc.to_dict() for d in docs.values() for sc in d.scenes)
    # the legend defaults to the case keys
    path = tmp_path / "pair.yaml"
    path.write_text("name: p\nspecies: [{name: L, d: 2.0, fraction: 0.5}, {name: S, d: 1.0, fraction: 0.5}]\n"
                    "theta: 25\ndepth: 20\nt_end: 100\ncases: {x: {}, y: {model: {evolve: [S]}}}\n"
                    "overlays: [{name: q, cases: [y, x]}]\n")
    doc = read_scene_document(path)
    assert [(o.name, o.cases, o.legend) for o in doc.overlays] == [("p-q", ("p-y", "p-x"), ("y", "x"))]
    assert doc.compare == {"phi_composition": False} and len(doc.scenes) == 2


def test_defaults_are_filled():
    sc = load_scene(dict(BASE, dem={}))
    assert sc.model["numerics"]["cells"] > 0 and sc.model["velocity"] == "solve"
    assert sc.dem["contact"]["restitution"] == 0.88 and sc.dem["small"]["base"] == [8, 8]
    assert sc.parameters.name == "calibrated" and sc.parameters.calibrated        # the committed fit
    assert sc.profile_times()[0] == 0 and sc.profile_times()[-1] == 100


def test_small_variant_keeps_mixture_and_angle():
    paper = load_scene(ROOT / "config/scenes/tern-2-lnb.yaml")
    small = paper.at_variant("small")
    assert (small.fractions, small.diameters, small.theta_deg, small.init) == \
        (paper.fractions, paper.diameters, paper.theta_deg, paper.init)
    assert small.dem["base"] == [8, 8] and small.depth == 15 and small.t_end == 700
    # a restart time is profiled; the well-mixed point is the DEM's, known once it has run
    assert small.dem["restart_model_at"] == "well_mixed" and small.profile_times() == [0, 100, 500, 700]
    assert 1000.0 in paper.profile_times() and paper.dem["restart_model_at"] == 1000
    # tern-3-lnb: restarted at a time of the small run only (the paper's run ends at t = 1000)
    paper = load_scene(ROOT / "config/scenes/tern-3-lnb.yaml")
    small = paper.at_variant("small")
    assert (small.dem["base"], small.depth, small.t_end, small.dem["restart_model_at"]) == ([12, 12], 30, 600, 300)
    assert small.profile_times() == [0, 200, 300, 400, 500, 600] and paper.dem["restart_model_at"] is None
    with pytest.raises(SceneError, match="model-only"):
        load_scene(BASE).at_variant("small")


@pytest.mark.parametrize("change, field, words", [
    ({"theta": "steep"}, "theta", "not of type"),
    ({"species": [{"name": "L", "d": 2.0}]}, "species[0].fraction", "required field is missing"),
    ({"species": [{"name": "L", "d": 2.0, "fraction": 1.0}]}, "species", "smallest must be 1"),
    ({"model": {"mu_m": 0.3}}, "model.mu_m", "must exceed mu_s"),
    ({"model": {"numerics": {"cells": 3}}}, "model.numerics.cells", "at least 8"),
    ({"dem": {"base": [5, 20]}}, "dem.base", "narrower than 4 largest diameters"),
    ({"theta": 50, "dem": {}}, "theta", "DEM scene needs"),
    ({"colour": "red"}, "colour", "unknown field"),
])
def test_bad_scene_names_field_and_reason(change, field, words):
    with pytest.raises(SceneError) as err:
        load_scene(dict(BASE, **change))
    assert err.value.field == field and words in err.value.reason


def test_file_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nspecies: [\n")
    with pytest.raises(SceneError, match="bad.yaml: <file>: not valid YAML"):
        read_scene_file(bad)


def test_overrides_and_resolved_round_trip(tmp_path):
    over = parse_overrides(["model.mu_s=0.36", "theta=27", "model.numerics.cells=40"])
    assert over == {"model": {"mu_s": 0.36, "numerics": {"cells": 40}}, "theta": 27}
    sc = load_scene(ROOT / "config/scenes/tern-1.5.yaml", overrides=over).at_variant("small")
    assert sc.params["mu_s"] == 0.36 and sc.parameters.overridden == ("mu_s",)
    write_scene(sc, tmp_path / "scene.yaml")
    again = load_scene(tmp_path / "scene.yaml")
    assert again.to_dict() == sc.to_dict() and again.variant == "small"
    with pytest.raises(SceneError, match="KEY=VALUE"):
        parse_overrides(["theta"])


def test_bulk_band_is_two_largest_diameters_at_most_a_quarter():
    assert bulk_band([2.0, 1.0], 28.0) == 4.0
    assert bulk_band([3.0, 1.0], 8.0) == 2.0


def test_a_scene_without_small_variant_says_why():
    paper = load_scene(ROOT / "config/scenes/tern-3.yaml")
    assert paper.at_variant("paper").depth == 50
    with pytest.raises(SceneError, match="no small-scale DEM variant: the well-mixed 3:2:1 layer arrests"):
        paper.at_variant("small")
