"""Impossible frames of a real LAMMPS run are refused (issue 34.2): each check of
``analysis.dem.runs.FrameChecker`` on one damaged frame of the session's tiny run, and a log
that reports an ERROR. Each refusal is one line naming the dump file, the frame's time step,
the atom and the check, and exit status 2 of ``python -m analysis dem``."""

from __future__ import annotations

import gzip
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.__main__ import main as analysis_main
from scene.dump import dump_files

pytestmark = pytest.mark.lammps


def copy_run(tiny_lammps_run, tmp_path: Path) -> Path:
    """A copy of the session's run (its dumps, dem.json, finished.txt, log) to damage."""
    run = tmp_path / "run"
    shutil.copytree(tiny_lammps_run.run, run, ignore=shutil.ignore_patterns("restart"))
    return run


def middle_frame(run: Path) -> tuple[int, Path]:
    """The step and file of a frame half way through the run (neither the first nor the last)."""
    frames = dump_files(run)
    return frames[len(frames) // 2]


def rewrite_frame(path: Path, change) -> None:
    """Rewrite one dump file with its atoms replaced by ``change(atoms: DataFrame)`` (header kept,
    the atom count updated)."""
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as fh:
        lines = fh.read().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    columns = lines[start - 1].split()[2:]
    atoms = change(pd.DataFrame([line.split() for line in lines[start:]], columns=columns).astype(float))
    body = [" ".join(f"{v:.10g}" for v in row) for row in atoms.to_numpy()]
    header = lines[:start]
    header[3] = str(len(atoms))              # ITEM: NUMBER OF ATOMS
    with opener(path, "wt") as fh:
        fh.write("\n".join(header + body) + "\n")


def refusal(run: Path, tmp_path: Path, capsys) -> str:
    """The analysis command line on ``run``: exit 2 and one line (returned); no output left."""
    out = tmp_path / "tables"
    rc = analysis_main(["dem", str(run), "-o", str(out)])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, err
    assert not out.exists() and [p.name for p in tmp_path.iterdir() if p.name.startswith(".tables")] == []
    return lines[0]


def test_the_real_run_passes_every_frame_check(tiny_lammps_run, tmp_path, capsys):
    out = tmp_path / "tables"
    assert analysis_main(["dem", str(tiny_lammps_run.run), "-o", str(out)]) == 0, capsys.readouterr().err
    ts = pd.read_csv(out / "timeseries.csv")
    assert len(ts) == len(dump_files(tiny_lammps_run.run)) == 5 and ts["t"].tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert np.isfinite(ts.to_numpy()).all()


#: (id, the check named, words of the reason) of a damage to the middle frame (:func:`damage`)
DAMAGES = [
    ("one-sphere-far-above", "above the bed", "y = 1e+12"),
    ("x-and-y-swapped", "frozen base", "from where it lay at timestep 0"),
    ("a-base-sphere-moved", "frozen base", "moved 0.2 d_s from where it lay at timestep 0"),
    ("an-id-repeated-another-missing", "every atom id once", "appears 2 times in the frame"),
    ("an-atom-lost", "atoms of type", "in the frame"),
    ("a-nan", "finite values", "vx = 'nan' is not a finite number"),
    ("an-infinity", "finite values", "y = 'inf' is not a finite number"),
    ("a-radius-changed", "radius", "0.6, but type 1 (species L) has radius 0.75"),
    ("outside-the-box", "inside the periodic box", "z = 9.5 outside [0, 6] by more than 1 d_s"),
]


def damage(name: str, atoms: pd.DataFrame) -> tuple[pd.DataFrame, int]:
    """The frame's atoms with damage ``name``, and the atom id the refusal must name (0: any)."""
    flowing = atoms.index[atoms["type"] != 4]
    base = atoms.index[atoms["type"] == 4]
    first = int(atoms.loc[flowing[0], "id"])
    if name == "one-sphere-far-above":
        atoms.loc[flowing[0], "y"] = 1e12
    elif name == "x-and-y-swapped":             # the header unchanged: every base sphere moves
        atoms[["x", "y"]] = atoms[["y", "x"]].to_numpy()
        return atoms, 0
    elif name == "a-base-sphere-moved":
        atoms.loc[base[0], "x"] += 0.2
        return atoms, int(atoms.loc[base[0], "id"])
    elif name == "an-id-repeated-another-missing":
        same_type = atoms.index[atoms["type"] == atoms.loc[flowing[0], "type"]]
        atoms.loc[same_type[1], "id"] = first
    elif name == "an-atom-lost":
        return atoms.drop(index=flowing[0]), 0
    elif name == "a-nan":
        atoms.loc[flowing[0], "vx"] = np.nan
    elif name == "an-infinity":
        atoms.loc[flowing[0], "y"] = np.inf
    elif name == "a-radius-changed":
        large = atoms.index[atoms["type"] == 1]
        atoms.loc[large[0], "radius"] = 0.6
        return atoms, int(atoms.loc[large[0], "id"])
    elif name == "outside-the-box":
        atoms.loc[flowing[0], "z"] = 9.5
    else:
        raise KeyError(name)
    return atoms, first


@pytest.mark.parametrize("name, check, words", DAMAGES, ids=[d[0] for d in DAMAGES])
def test_a_damaged_frame_is_refused_naming_file_step_atom_and_check(tiny_lammps_run, tmp_path, capsys,
                                                                    name, check, words):
    run = copy_run(tiny_lammps_run, tmp_path)
    step, path = middle_frame(run)
    named = {}

    def change(atoms):
        atoms, named["atom"] = damage(name, atoms)
        return atoms

    rewrite_frame(path, change)
    line = refusal(run, tmp_path, capsys)
    assert line.startswith(f"error: {path}: "), line
    assert f"timestep {step}" in line and check in line and words in line, line
    if named["atom"]:
        assert f"atom {named['atom']}:" in line, line


def test_a_log_reporting_an_error_damages_the_run_whatever_the_markers_say(tiny_lammps_run, tmp_path, capsys):
    run = copy_run(tiny_lammps_run, tmp_path)
    assert (run / "finished.txt").is_file()
    with open(run / "log.lammps", "a") as fh:
        fh.write("ERROR: Lost atoms: original 157 current 156 (src/thermo.cpp:494)\n")
    n_lines = len((run / "log.lammps").read_text().splitlines())
    line = refusal(run, tmp_path, capsys)
    assert line.startswith(f"error: {run / 'log.lammps'}: line {n_lines}: ERROR: Lost atoms"), line
    assert "LAMMPS reported an error, so the run is damaged whatever dem.json and finished.txt say" in line


def test_profile_times_outside_the_run_are_refused_not_dropped(tiny_lammps_run, tmp_path, capsys):
    out = tmp_path / "tables"
    rc = analysis_main(["dem", str(tiny_lammps_run.run), "--profile-times", "0", "1", "5", "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err == (f"error: <command line>: --profile-times: times [5.0] lie outside the run (t = 0 to 2, "
                               f"{tiny_lammps_run.run / 'dem.json'}): there is no frame to average")
    assert not out.exists()


def test_snapshots_refuse_a_damaged_frame_too(tiny_lammps_run, tmp_path):
    from analysis.dem.runs import RunError
    from analysis.dem.tables import frames_near

    run = copy_run(tiny_lammps_run, tmp_path)
    step, path = middle_frame(run)
    assert [f.timestep for f in frames_near(run, [0.0, 1.0, 2.0])][1] == step
    rewrite_frame(path, lambda atoms: damage("one-sphere-far-above", atoms)[0])
    with pytest.raises(RunError, match=rf"flow\.{step}\.gz: timestep {step}, atom \d+: above the bed: y = 1e\+12"):
        frames_near(run, [0.0, 1.0, 2.0])
