"""Each DEM seed's tables, as the verdicts read them (one summary per seed)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd


def read_seed_tables(dem_dir: str | Path) -> tuple[list[pd.DataFrame] | None, list[pd.DataFrame] | None]:
    """The per-seed ``timeseries.csv`` and ``profiles.csv`` of a DEM case's tables folder.

    ``analysis.dem.tables.analyse_runs`` writes them under ``seeds/<seed>/`` when several seeds
    were analysed (the seeds listed in ``dem_analysis.json``); ``(None, None)`` for one seed.

    Raises
    ------
    FileNotFoundError
        Several seeds analysed but a seed's tables are missing.
    """
    dem_dir = Path(dem_dir)
    seeds = json.loads((dem_dir / "dem_analysis.json").read_text())["seeds"]
    if len(seeds) < 2:
        return None, None
    folders = [dem_dir / "seeds" / str(s) for s in seeds]
    missing = [str(f) for f in folders if not (f / "timeseries.csv").is_file() or not (f / "profiles.csv").is_file()]
    if missing:
        raise FileNotFoundError(f"{dem_dir}: per-seed tables missing ({', '.join(missing)}): rerun dem_bin")
    return ([pd.read_csv(f / "timeseries.csv") for f in folders], [pd.read_csv(f / "profiles.csv") for f in folders])
