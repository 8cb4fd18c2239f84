"""Both models of one DEM case, one phi_max as in the paper and the composition-dependent
phi_max(f), against the DEM: the errors of each, how the option changes them, and the figure
(the workflow's ``phi_composition_compare`` rule)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import pandas as pd

from analysis.compare import compare_with_tables, gap_change
from scene import Scene

from . import figures as cf

#: the two models: label in the table, label in the figure
MODELS = (("phi_max (paper)", "model, phi_max (paper)"), ("phi_max(f)", "model, phi_max(f)"))


@dataclasses.dataclass
class PhiCompositionComparison:
    """What :func:`compare_phi_composition` gives: the errors of both models (``table``), the
    change of each error by the option (``gap``, :func:`analysis.compare.gap_change`) and the figure."""

    table: pd.DataFrame
    gap: pd.DataFrame
    figure: Any


def compare_phi_composition(scene: Scene, case: str, paper_model_dir: str | Path, composition_model_dir: str | Path,
                            dem_dir: str | Path, out_dir: str | Path) -> PhiCompositionComparison:
    """Compare both models with the DEM (each comparison's tables under ``out_dir/<model dir name>``)."""
    rows, tables = [], {}
    for (label, figure_label), model_dir in zip(MODELS, (Path(paper_model_dir), Path(composition_model_dir))):
        # the tables compare read are drawn too (not read again)
        summary, dem_tables, tables[figure_label] = compare_with_tables(model_dir, dem_dir,
                                                                        Path(out_dir) / model_dir.name, name=case)
        rows.append({"model": label, **{k: v for k, v in summary.items() if k != "scene"}})
    table = pd.DataFrame(rows)
    table.insert(1, "chi_phi", scene.params["chi_phi"])
    # does phi_max(f) narrow the model-DEM gap? each error of the paper's model against the option's
    gap = gap_change(rows[0], rows[1])
    figure = cf.phi_composition_figure(scene.species_names, scene.diameters, dem_tables, tables, scene.t_end)
    return PhiCompositionComparison(table=table, gap=gap, figure=figure)
