"""The verdicts of a run as Markdown tables (what the README and a closing note quote).

    python scripts/verdict_table.py [results/verdicts.csv] [--cases] [--mutations [results/mutations.csv]]

Default: one row per case and observable: the comparison error E, u_val and its parts (u_D,
u_input, u_num), the degrees of freedom, the interval for the model error, the smallest error
detected at the stated power (X, and as a share of the DEM signal), the seeds that would bring X
to half the signal (from the measured seed spread; "-": none would, or one seed) and the verdict; then the
set-up effects that were measured (signed effect, noise, seeds, status, where it applies) and
the slip limit's findings; where the segregation was also judged on the DEM's own flow, those
rows beside the coupled model's and what each pair says (analysis.verdicts.kinematic).
``--cases``: one row per case with its counts per verdict and the largest |t|.
``--mutations``: the mutation table (which verdicts each injected model error flipped, and why
the others did not). ``--scale FILE...``: each scale study's effects (a change per row, an
observable per column, effect +- noise, bold where resolved). ``--bases``: the base study (slip, the DEM's flow speed, the comparison
and the cost per scene and base, analysis.accuracy.study.base_study). Reads the tables the workflow writes (``rule verdicts``, ``rule
mutation_table``); a missing file or a table without the expected columns exits with code 2 and
one line.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from analysis.verdicts.kinematic import attribution  # noqa: E402
from analysis.verdicts.rules import COUPLED, KINEMATIC  # noqa: E402
from analysis.verdicts.setup import OVER_LIMIT, WITHIN_LIMIT  # noqa: E402

REQUIRED = ("case", "kind", "observable", "E", "u_val", "detectable", "verdict")
MUTATION_REQUIRED = ("case", "model", "perturbation", "observable", "flipped", "why")
BASE_REQUIRED = ("scene", "label", "own_base", "slip_excess", "within_limit", "v_avg_dem", "v_avg_dem_change", "v_avg_rel",
                 "base_spheres", "dem_s_per_time", "seeds")
SCALE_REQUIRED = ("term", "variant", "observable", "unit", "effect", "noise", "seeds_variant", "seeds_baseline")
VERDICTS = ("agrees", "deviates", "set-up limited", "inconclusive")


def _refuse(where: str, field: str, reason: str) -> None:
    print(f"error: {where}: {field}: {reason}", file=sys.stderr)
    raise SystemExit(2)


def _number(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.3g}"


def read_table(path: Path, required=REQUIRED, what: str = "a verdicts table"):
    """A table of the run, refused (exit 2) when it is missing or lacks the expected columns."""
    import pandas as pd

    if not path.is_file():
        _refuse(str(path), "file", "not found (run `snakemake` or `snakemake results/verdicts.csv` first)")
    try:
        table = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        _refuse(str(path), "file", f"not a CSV table ({type(exc).__name__})")
    missing = [c for c in required if c not in table.columns]
    if missing:
        _refuse(str(path), missing[0], f"column missing: not {what}")
    if table.empty:
        _refuse(str(path), "rows", "the table has no rows")
    return table


def observable_rows(table) -> list[str]:
    """Markdown rows, one per case and observable, then the measured set-up effects."""
    head = ["case", "observable", "E", "u_D", "u_input", "u_num", "u_val", "dof", "model error in", "X (power)",
            "X / signal", "seeds for X = signal / 2", "verdict"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table[table["kind"] == "verdict"].iterrows():
        model = r.get("model", COUPLED)
        interval = "-" if not math.isfinite(r.get("interval_low", math.nan)) else \
            f"[{r['interval_low']:.3g}, {r['interval_high']:.3g}]"
        verdict = str(r["verdict"])
        if verdict == "agrees":
            verdict += f" within +-{r['detectable']:.2g}"
        elif verdict == "set-up limited" and isinstance(r.get("setup_term"), str):
            verdict += f" ({r['setup_term']} {r['setup_effect']:+.2g})"
        observable = str(r["observable"]) if not isinstance(model, str) or model == COUPLED else \
            f"{r['observable']} ({model})"
        cells = [str(r["case"]), observable] + [_number(r.get(c)) for c in
                                                          ("E", "u_D", "u_input", "u_num", "u_val", "dof")]
        seeds = r.get("seeds_needed", math.nan)
        cells += [interval, _number(r["detectable"]), _number(r.get("detectable_fraction")),
                  "-" if not math.isfinite(seeds) else str(int(seeds)), verdict]
        lines.append("| " + " | ".join(cells) + " |")
    setup = table[(table["kind"] == "set-up")
                  & table["verdict"].isin(["resolved", "not resolved", OVER_LIMIT, WITHIN_LIMIT])]
    if len(setup):
        lines += ["", "| case | set-up term | observable | effect on model - DEM | noise | seeds a side | status | applies |",
                  "|---|---|---|---|---|---|---|---|"]
        for _, r in setup.iterrows():
            lines.append(f"| {r['case']} | {r['setup_term']} | {r['observable']} | {_number(r['setup_effect'])} | "
                         f"{_number(r['setup_noise'])} | {int(r['setup_seeds'])} | {r['verdict']} | "
                         f"{r['setup_applies']} |")
    found = attribution(table)
    if len(found):
        lines += ["", f"| case | observable | coupled | {KINEMATIC} | finding |", "|---|---|---|---|---|"]
        lines += [f"| {r.case} | {r.observable} | {r.coupled} | {r.kinematic} | {r.finding} |"
                  for r in found.itertuples()]
    return lines


def case_rows(table) -> list[str]:
    """Markdown rows, one per case: counts per verdict and the largest |t|."""
    lines = ["| case | seeds | " + " | ".join(VERDICTS) + " | largest abs(t) (observable) |",
             "|" + "---|" * (len(VERDICTS) + 3)]
    keys = ["case", "model"] if "model" in table else ["case"]
    for key, group in table[table["kind"] == "verdict"].groupby(keys, sort=False):
        case = key[0] if len(keys) == 1 or key[1] == COUPLED else f"{key[0]} ({key[1]})"
        counts = group["verdict"].value_counts()
        judged = group[group["t"].notna()] if "t" in group else group.iloc[:0]
        worst = "-" if judged.empty else \
            f"{judged['t'].abs().max():.3g} ({judged.loc[judged['t'].abs().idxmax(), 'observable']})"
        lines.append(f"| {case} | {int(group['n_seeds'].max())} | "
                     + " | ".join(str(counts.get(v, 0)) for v in VERDICTS) + f" | {worst} |")
    return lines


def mutation_rows(table) -> list[str]:
    """Markdown rows, one per case and injected error: what flipped to deviates, and why the rest did not."""
    lines = ["| case | model | perturbation | flipped to deviates | not flipped (why) |", "|---|---|---|---|---|"]
    for (case, model, name), block in table.groupby(["case", "model", "perturbation"], sort=False):
        flipped = ", ".join(block.loc[block["flipped"].astype(bool), "observable"]) or "none"
        kept = "; ".join(f"{r.observable}: {r.why}" for r in block.itertuples() if not bool(r.flipped)) or "-"
        lines.append(f"| {case} | {model} | {name} | {flipped} | {kept} |")
    return lines


def base_rows(table) -> list[str]:
    """Markdown rows of the base study, one per scene and base (its own base first); the slip
    excess and the DEM's v_avg with their seed noise where the study ran several seeds."""
    head = ["scene", "base", "slip excess", "within the slip limit", "DEM v_avg", "DEM v_avg vs own base",
            "model-vs-DEM v_avg", "base spheres", "DEM s per unit time", "seeds"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]

    def with_noise(value, noise, form):
        return f"{value:{form}} ± {noise:.3f}" if math.isfinite(noise) else f"{value:{form}}"

    for r in table.itertuples():
        lines.append("| " + " | ".join([
            str(r.scene), str(r.label), with_noise(r.slip_excess, getattr(r, "slip_excess_noise", math.nan), "+.3f"),
            "yes" if bool(r.within_limit) else "no",
            with_noise(r.v_avg_dem, getattr(r, "v_avg_dem_noise", math.nan), ".3f"),
            f"{r.v_avg_dem_change:+.0%}", f"{r.v_avg_rel:.2f}", str(int(r.base_spheres)), f"{r.dem_s_per_time:.2f}",
            str(int(r.seeds))]) + " |")
    return lines


def scale_rows(table, title: str) -> list[str]:
    """Markdown rows of one scale study: per change, the signed effect on model minus DEM of every
    observable with its one-sigma seed noise (y_com in d_s, the others relative to the DEM level),
    in bold where resolved (analysis.verdicts.setup.is_resolved at the 5 % level)."""
    from analysis.verdicts.setup import is_resolved

    observables = list(dict.fromkeys(table["observable"]))
    units = {obs: "d_s" if unit == "d_s" else "rel." for obs, unit in zip(table["observable"], table["unit"])}
    lines = [f"{title}:", "", "| change | seeds a side | " + " | ".join(f"{o} ({units[o]})" for o in observables)
             + " |", "|" + "---|" * (len(observables) + 2)]
    for variant, block in table.groupby("variant", sort=False):
        cells = {}
        for r in block.itertuples():
            seeds = int(min(r.seeds_variant, r.seeds_baseline))
            text = "-" if not math.isfinite(r.effect) else f"{r.effect:+.3f} ± {r.noise:.3f}"
            cells[r.observable] = f"**{text}**" if is_resolved(r.effect, r.noise, seeds, 0.05) else text
        lines.append(f"| {variant} | {seeds} | " + " | ".join(cells.get(o, "-") for o in observables) + " |")
    return lines


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("table", nargs="?", default="results/verdicts.csv", type=Path)
    p.add_argument("--cases", action="store_true", help="one row per case: counts per verdict")
    p.add_argument("--mutations", nargs="?", const=Path("results/mutations.csv"), type=Path,
                   help="the mutation table (default results/mutations.csv)")
    p.add_argument("--bases", nargs="?", const=Path("results/accuracy/base_roughness/roughness.csv"), type=Path,
                   help="the base study (default results/accuracy/base_roughness/roughness.csv)")
    p.add_argument("--scale", nargs="+", type=Path, metavar="SMALL_SCALE_CSV",
                   help="scale studies (results/accuracy/dem_scale/<case>/small_scale.csv or a record's): "
                        "the effect of each change with its noise, one table each")
    args = p.parse_args(argv)
    if args.scale:
        for path in args.scale:
            print("\n".join(scale_rows(read_table(path, SCALE_REQUIRED, "a scale study table"), path.parent.name)))
            print()
        return 0
    if args.bases is not None:
        print("\n".join(base_rows(read_table(args.bases, BASE_REQUIRED, "a base study table"))))
        return 0
    if args.mutations is not None:
        print("\n".join(mutation_rows(read_table(args.mutations, MUTATION_REQUIRED, "a mutation table"))))
        return 0
    table = read_table(args.table)
    print("\n".join(case_rows(table) if args.cases else observable_rows(table)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
