"""The verdicts of a run as a Markdown table (what the README and a closing note quote).

    python scripts/verdict_table.py [results/verdicts.csv] [--cases]

Default: one row per case and observable (difference RMS, each budget term, z, verdict and
the largest term where it deviates). ``--cases``: one row per case with its counts of
``agrees`` / ``deviates`` / ``inconclusive`` and the worst z. Reads the table the workflow
writes (``rule verdicts``); a missing file or a table without the verdict columns exits
with code 2 and one line.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

REQUIRED = ("case", "observable", "difference_rms", "sigma", "z", "verdict")


def _refuse(where: str, field: str, reason: str) -> None:
    print(f"error: {where}: {field}: {reason}", file=sys.stderr)
    raise SystemExit(2)


def _number(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.3g}"


def read_verdicts(path: Path):
    """The verdict table, refused (exit 2) when it is missing or lacks the verdict columns."""
    import pandas as pd

    if not path.is_file():
        _refuse(str(path), "file", "not found (run `snakemake` or `snakemake results/verdicts.csv` first)")
    try:
        table = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        _refuse(str(path), "file", f"not a CSV table ({type(exc).__name__})")
    missing = [c for c in REQUIRED if c not in table.columns]
    if missing:
        _refuse(str(path), missing[0], "column missing: not a verdicts table")
    if table.empty:
        _refuse(str(path), "rows", "the table has no verdicts")
    return table


def observable_rows(table) -> list[str]:
    """Markdown rows, one per case and observable, with every budget term the table carries."""
    terms = [c for c in table.columns if c.startswith("sigma_")]
    head = ["case", "observable", "difference (RMS)"] + [c.removeprefix("sigma_") for c in terms] + ["z", "verdict"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table.iterrows():
        verdict = str(r["verdict"])
        if verdict == "deviates" and isinstance(r.get("largest_term"), str) and r["largest_term"]:
            verdict += f" ({r['largest_term']})"
        cells = [str(r["case"]), str(r["observable"]), _number(r["difference_rms"])]
        cells += [_number(r[c]) for c in terms] + [_number(r["z"]), verdict]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def case_rows(table) -> list[str]:
    """Markdown rows, one per case: counts per verdict and the largest z."""
    lines = ["| case | agrees | deviates | inconclusive | largest z (observable) |", "|---|---|---|---|---|"]
    for case, group in table.groupby("case", sort=False):
        counts = group["verdict"].value_counts()
        judged = group[group["z"].notna()]
        worst = "-" if judged.empty else \
            f"{judged['z'].max():.3g} ({judged.loc[judged['z'].idxmax(), 'observable']})"
        lines.append(f"| {case} | {counts.get('agrees', 0)} | {counts.get('deviates', 0)} | "
                     f"{counts.get('inconclusive', 0)} | {worst} |")
    return lines


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("table", nargs="?", default="results/verdicts.csv", type=Path)
    p.add_argument("--cases", action="store_true", help="one row per case: counts per verdict")
    args = p.parse_args(argv)
    table = read_verdicts(args.table)
    print("\n".join(case_rows(table) if args.cases else observable_rows(table)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
