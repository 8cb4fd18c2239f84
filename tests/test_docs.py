"""The documentation stays true to the repository: the README short and self-contained, every
relative link of README.md and docs/*.md pointing at a file, config/README.md what the config
schema says, and the benchmark records written where and only where they should be."""

from __future__ import annotations

import importlib.util
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _module(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


config_readme = _module(ROOT / "scripts" / "config_readme.py", "config_readme")
record = _module(ROOT / "benchmarks" / "record.py", "benchmark_record")

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: a markdown link [text](target) or an image ![alt](target); the target up to a space or ')'
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


# --- README ---------------------------------------------------------------------------------------
def test_readme_is_a_short_guide_that_stands_alone():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) < 300
    assert "../shared" not in text
    for name in ("docs/model.md", "docs/INTERFACES.md", "config/README.md", "benchmarks/results"):
        assert name in text, f"README.md does not point to {name}"


def _tracked_text_files() -> list[Path]:
    done = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True)
    if done.returncode != 0:                                   # not a git checkout: the documents alone
        return DOCS + [ROOT / "config" / "README.md", *sorted((ROOT / "benchmarks").glob("*.py"))]
    paths = [ROOT / line for line in done.stdout.splitlines()]
    return [p for p in paths if p.suffix in {".py", ".md", ".yaml", ".smk", ".rst", ".sh", ".toml", ".json", ""}
            and p.is_file() and p != Path(__file__).resolve()]


def test_nothing_points_outside_the_repository():
    """A user's clone has no ../shared beside it: no file of the repository may send them there."""
    outside = ("../shared", "shared/anchors", "shared/MODEL", "shared/SCENES", "LAMMPS_NOTES")
    found = [str(p.relative_to(ROOT)) for p in _tracked_text_files()
             if any(word in p.read_text(errors="replace") for word in outside)]
    assert found == []


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_points_to_an_existing_file(doc):
    text = re.sub(r"```.*?```", "", doc.read_text(), flags=re.S)     # code blocks hold no links
    broken = []
    for target in LINK.findall(text):
        if re.match(r"^[a-z]+:", target) or target.startswith("#"):
            continue                                                   # a URL or an anchor of the page
        path = (doc.parent / target.split("#")[0]).resolve()
        if not path.exists():
            broken.append(target)
    assert not broken, f"{doc.relative_to(ROOT)}: links to missing files: {broken}"


def test_the_docs_the_readme_promises_exist():
    for name in ("model.md", "INTERFACES.md"):
        assert (ROOT / "docs" / name).is_file()
    model = (ROOT / "docs" / "model.md").read_text()
    for word in ("alpha0", "mu(I)", "phi_max", "open point", "calibrated"):
        assert word.lower() in model.lower(), word


# --- config/README.md -------------------------------------------------------------------------------
def test_config_readme_is_what_the_schema_says():
    """config/README.md is generated; regenerate with python3 scripts/config_readme.py."""
    assert (ROOT / "config" / "README.md").read_text() == config_readme.render(), \
        "config/README.md is out of date with workflow/schemas/config.schema.yaml: run python3 scripts/config_readme.py"


def test_config_readme_lists_every_key_with_its_default_and_description():
    text = (ROOT / "config" / "README.md").read_text()
    rows = config_readme.keys(config_readme.load(config_readme.SCHEMA), config_readme.SCHEMA)
    assert {"scenes", "variant", "calibration.shear.enabled", "accuracy.dem_scale.scenes",
            "verdicts.significance", "verdicts.power"} <= {r["key"] for r in rows}
    for r in rows:
        line = next((ln for ln in text.splitlines() if ln.startswith(f"| `{r['key']}` |")), None)
        assert line is not None, f"{r['key']} missing from config/README.md"
        if not r["section"]:
            assert r["default"] in line, r["key"]
        assert config_readme.cell(r["description"]) in line, r["key"]


def test_every_config_key_has_a_description():
    rows = config_readme.keys(config_readme.load(config_readme.SCHEMA), config_readme.SCHEMA)
    assert [r["key"] for r in rows if not r["description"]] == []


def test_the_generator_follows_refs_and_checks(tmp_path):
    (tmp_path / "part.yaml").write_text(yaml.safe_dump(
        {"$defs": {"s": {"type": "object", "properties": {"x": {"type": "number", "default": 1.5,
                                                                 "description": "from the part"}}}}}))
    (tmp_path / "main.yaml").write_text(yaml.safe_dump(
        {"type": "object", "properties": {
            "sec": {"$ref": "part.yaml#/$defs/s", "type": "object", "default": {}, "description": "a section",
                    "properties": {"y": {"type": "string", "enum": ["a", "b"], "default": "a",
                                         "description": "own"}}},
            "top": {"type": "boolean", "default": False, "description": "a flag"}}}))
    text = config_readme.render(tmp_path / "main.yaml")
    assert "| `sec.x` | number | `1.5` | from the part |" in text
    assert "| `sec.y` | `a` \\| `b` | `\"a\"` | own |" in text
    assert "| `top` | boolean | `false` | a flag |" in text
    out = tmp_path / "README.md"
    check = [sys.executable, str(ROOT / "scripts" / "config_readme.py"), "--schema", str(tmp_path / "main.yaml"),
             "-o", str(out)]
    assert subprocess.run(check + ["--check"], capture_output=True).returncode == 1
    assert subprocess.run(check, capture_output=True).returncode == 0
    assert subprocess.run(check + ["--check"], capture_output=True).returncode == 0


# --- benchmark records ------------------------------------------------------------------------------
class _Args:
    def __init__(self, no_record=False, record_dir=None):
        self.no_record, self.record_dir = no_record, record_dir


def test_a_benchmark_records_its_figures_in_a_dated_file(tmp_path, capsys):
    with record.Recorder("probe", _Args(record_dir=tmp_path), argv=["benchmarks/probe.py", "--x", "1"]) as rec:
        print("measured 1.5 s")
        rec.figures["wall_s"] = 1.5
        rec.machine["ns_per_atom_step"] = 90.0
    files = sorted(tmp_path.glob("*-probe.json"))
    assert len(files) == 1 and re.fullmatch(r"\d{4}-\d\d-\d\d-probe\.json", files[0].name)
    rec_ = json.loads(files[0].read_text())
    assert rec_["figures"] == {"wall_s": 1.5}
    assert rec_["command"] == "python3 benchmarks/probe.py --x 1"
    assert rec_["printed"] == ["measured 1.5 s"]
    assert rec_["machine"]["ns_per_atom_step"] == 90.0 and "load_average" in rec_["machine"]
    assert {"date", "commit", "dirty", "source"} <= set(rec_)
    # a second record the same day gets its own file
    with record.Recorder("probe", _Args(record_dir=tmp_path), argv=["probe"]) as rec:
        rec.figures["wall_s"] = 2.0
    assert len(list(tmp_path.glob("*-probe*.json"))) == 2
    assert record.latest("probe", tmp_path)["figures"]["wall_s"] in (1.5, 2.0)


def test_no_record_and_nothing_measured_write_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv(record.ENV, str(tmp_path))
    with record.Recorder("probe", _Args(no_record=True)) as rec:
        rec.figures["wall_s"] = 1.0
    with record.Recorder("probe", _Args()):
        print("nothing measured")
    with pytest.raises(RuntimeError):
        with record.Recorder("probe", _Args()) as rec:
            rec.figures["wall_s"] = 1.0
            raise RuntimeError("failed")
    assert list(tmp_path.iterdir()) == []


def test_every_benchmark_script_records_and_takes_no_record():
    tracked = {p for p in _tracked_text_files() if p.parent == ROOT / "benchmarks"}
    for script in sorted((ROOT / "benchmarks").glob("*.py")):
        if script.name == "record.py" or (tracked and script not in tracked):
            continue                                            # not (yet) part of the repository
        text = script.read_text()
        if "def main" not in text:
            continue
        assert "record.Recorder(" in text and "record.add_arguments(" in text, script.name


def test_the_seeded_records_are_readable():
    for path in sorted((ROOT / "benchmarks" / "results").glob("*.json")):
        r = json.loads(path.read_text())
        assert path.name.startswith(r["date"][:10]) and r["benchmark"] in path.name, path.name
        assert r["figures"] and r["source"], path.name
