"""The stiff/extreme model suite's table (continuum.studies.run_suite): a finished case and a
refused one, each a row, the species' bounds of f before the message."""

import numpy as np

from continuum.studies import run_suite
from scene import read_scene_file

SUITE = """\
name: suite
description: a binary layer
species:
  - {name: L, d: 1.5, fraction: 0.5}
  - {name: S, d: 1.0, fraction: 0.5}
theta: 25
depth: 8
t_end: 5
model: {numerics: {cells: 16}}
cases:
  ok: {}
  gentle: {description: too gentle a slope to flow, theta: 12}
"""


def test_run_suite_rows_and_table(tmp_path):
    path = tmp_path / "suite.yaml"
    path.write_text(SUITE)
    rows, table = run_suite(read_scene_file(path))
    assert [r["case"] for r in rows] == ["suite-ok", "suite-gentle"]
    assert rows[1]["description"] == "too gentle a slope to flow"
    assert table["case"].tolist() == ["suite-ok", "suite-gentle"]
    assert table.loc[0, "outcome"] == "finished" and table.loc[0, "cells"] == 16
    assert table.columns[-1] == "message" and {"f_min_L", "f_max_S"} <= set(table.columns)
    assert 0 <= table.loc[0, "f_min_L"] <= 0.5 <= table.loc[0, "f_max_L"] <= 1
    assert table.loc[1, "outcome"] in ("refused", "failed") and table.loc[1, "message"]
    assert np.isfinite(table.loc[0, "sum_f_error"])
