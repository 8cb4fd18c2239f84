"""Recorded DEM scale studies: a study measured once and kept with the repository.

The scale study (a 16 x 16 base, the paper's depth; ``accuracy.dem_scale``) needs about an
hour of DEM per scene with three seeds a side, too much for the default run. ``config/verify.yaml``
runs it; ``scripts/record_scale_study.py`` then keeps each reference's table in a record, and
the verdicts of a later run whose case has the same DEM set-up carry those measured effects as
their set-up rows (``verdicts.recorded_scale_studies``), as if the study had run beside it.

A record is a folder ``<root>/<case>/`` holding the study's table (:data:`STUDY_TABLE`, as
:func:`analysis.accuracy.study.small_scale_terms` writes it, each row's note saying where it was
measured) and :data:`STUDY_FACTS`: the case, the set-up digest of the scene it was measured on
(:meth:`scene.Scene.setup_digest`), when, at which commit, by which command, with how many seeds
a side, and its cost. It applies only to a case whose set-up digest is the same: another
mixture, angle, depth, box, base, contact law or start-up shear is another set-up, and its
effects were not measured. A damaged record is refused, never read in.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Mapping

import pandas as pd

from scene import SceneError, atomic_output_dir, check_output_dir

STUDY_TABLE = "small_scale.csv"
STUDY_FACTS = "study.json"
RECORD_KIND = "scale-record"
#: what a record's facts must say
FACT_FIELDS = ("case", "setup_digest", "measured", "commit", "command", "seeds", "t_end", "cpu_minutes")
#: the study table's columns the verdicts read (analysis.verdicts.setup)
TABLE_COLUMNS = ("term", "observable", "unit", "effect", "noise", "seeds_variant", "seeds_baseline", "note",
                 "t_compared")


def read_study_table(path: str | Path) -> pd.DataFrame:
    """A scale study's table (:data:`TABLE_COLUMNS`, effect and noise numbers or empty), else
    :class:`scene.SceneError` naming the file and the column."""
    try:
        table = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise SceneError(str(path), "file", f"not a CSV table ({type(exc).__name__})") from None
    missing = [c for c in TABLE_COLUMNS if c not in table.columns]
    if missing:
        raise SceneError(str(path), missing[0], "missing column (not a scale study's table)")
    for column in ("effect", "noise"):
        bad = pd.to_numeric(table[column], errors="coerce").isna() & table[column].notna()
        if bad.any():
            row = int(bad.idxmax())
            raise SceneError(str(path), column, f"line {row + 2}: {table[column][row]!r} is not a number")
    return table


def read_record(folder: str | Path) -> tuple[pd.DataFrame, dict]:
    """A record's table and facts, each checked.

    Raises
    ------
    scene.SceneError
        Naming the file and the field: a missing or unreadable file, a missing fact or column,
        an effect or noise that is not a number.
    """
    folder = Path(folder)
    facts_path, table_path = folder / STUDY_FACTS, folder / STUDY_TABLE
    for path in (facts_path, table_path):
        if not path.is_file():
            raise SceneError(str(path), "file", "missing (a record holds both study.json and small_scale.csv)")
    try:
        facts = json.loads(facts_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise SceneError(str(facts_path), "file", f"not JSON ({exc})") from None
    if not isinstance(facts, dict):
        raise SceneError(str(facts_path), "file", "not a JSON object")
    missing = [f for f in FACT_FIELDS if f not in facts]
    if missing:
        raise SceneError(str(facts_path), missing[0], "missing")
    if facts["case"] != folder.name:
        raise SceneError(str(facts_path), "case", f"{facts['case']!r} in the folder of {folder.name!r}")
    table = read_study_table(table_path)
    return table, facts


def recorded_studies(root: str | Path, digests: Mapping[str, str]) -> tuple[dict[str, str], dict[str, str]]:
    """The records under ``root`` that apply to the run's cases: ``(applies, skipped)``.

    Parameters
    ----------
    root
        The records' folder (``verdicts.recorded_scale_studies``); a missing folder holds none.
    digests : mapping case -> set-up digest
        The run's DEM cases (:meth:`scene.Scene.setup_digest` of each at its variant).

    Returns
    -------
    applies : dict case -> table path
        The records of a case of the run with the same set-up digest.
    skipped : dict case -> reason
        The records of a case of the run measured on another set-up (not used).
    Records of cases the run does not have are left alone.
    """
    root = Path(root)
    applies, skipped = {}, {}
    if not root.is_dir():
        return applies, skipped
    for folder in sorted(p for p in root.iterdir() if p.is_dir()):
        if folder.name not in digests:
            continue
        _, facts = read_record(folder)
        if facts["setup_digest"] != digests[folder.name]:
            skipped[folder.name] = (f"{folder / STUDY_FACTS}: measured on another DEM set-up (digest "
                                    f"{facts['setup_digest']}, the scene's is {digests[folder.name]}): not used")
        else:
            applies[folder.name] = str(folder / STUDY_TABLE)
    return applies, skipped


def check_record(table_path: str | Path, case: str, out_root: str | Path) -> tuple[Path, pd.DataFrame]:
    """The record folder of ``case`` and the study table it will hold, both checked before
    anything is written: the table has the study's columns, and a folder already there is a
    previous record (:func:`scene.check_output_dir`), never a user's other files."""
    table = read_study_table(table_path)
    folder = Path(out_root) / case
    check_output_dir(folder, (STUDY_TABLE, STUDY_FACTS), field="--out", kind=RECORD_KIND, inputs=[table_path])
    return folder, table


def write_record(table_path: str | Path, case: str, setup_digest: str, out_root: str | Path, *,
                 measured: str, commit: str, command: str, cpu_minutes: float) -> Path:
    """Keep one reference's study table as a record ``<out_root>/<case>/`` (replaced whole,
    after :func:`check_record`).

    Each row's note gains where it was measured, so that the verdict's set-up row says it.
    The seeds a side and the duration come from the table itself.
    """
    folder, table = check_record(table_path, case, out_root)
    seeds = int(min(table["seeds_variant"].min(), table["seeds_baseline"].min()))
    where = f"recorded study: {measured}, commit {commit[:7]}, {seeds} seeds a side"
    table["note"] = [f"{n}; {where}" if isinstance(n, str) and n else where for n in table["note"]]
    facts = {"case": case, "setup_digest": setup_digest, "measured": measured, "commit": commit,
             "command": command, "seeds": seeds, "t_end": float(table["t_compared"].max()),
             "cpu_minutes": round(float(cpu_minutes), 1) if math.isfinite(cpu_minutes) else None}
    with atomic_output_dir(folder, kind=RECORD_KIND) as tmp:
        table.to_csv(Path(tmp) / STUDY_TABLE, index=False)
        (Path(tmp) / STUDY_FACTS).write_text(json.dumps(facts, indent=1) + "\n")
    return folder
