"""The verdicts as a reader meets them: one table at a glance and the band figures behind it.

:func:`band_figure` draws a case as the paper does (DEM symbols, model lines of the same colour
per species) with the budget on both: DEM seed means with error bars of one standard error,
the model with its one-sigma calibration band shaded. :func:`verdict_html` writes the table of
``results/verdicts.csv``, a row per case, coloured by its worst verdict, each row linking to
that case's figures embedded below it (a self-contained page, so it works inside the report).
"""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from analysis import figures as fg
from .kinematic import attribution
from .rules import AGREES, COUPLED, DEVIATES, INCONCLUSIVE, KINEMATIC, SETUP_LIMITED, VERDICT_ROW, power, significance

COLOURS = {AGREES: "#c8e6c9", DEVIATES: "#ffcdd2", INCONCLUSIVE: "#fff3c4", SETUP_LIMITED: "#e1d5f0"}


def band_figure(species: Sequence[str], diameters: Sequence[float], dem: pd.DataFrame, model: pd.DataFrame,
                band: pd.DataFrame | None, title: str = "", dem_prof: pd.DataFrame | None = None,
                model_prof_at: pd.DataFrame | None = None, band_prof: pd.DataFrame | None = None):
    """y_com(t) of every species and v_avg(t): DEM seed mean +- one standard error (symbols),
    model (line) +- its one-sigma calibration band (shaded), one colour per species; given the
    profiles (DEM, the model at the DEM's bins and its band there), a third panel with f_i(y) at
    the last DEM profile time, the one the profile verdicts judge."""
    import matplotlib.pyplot as plt

    colours = fg.species_colours(list(species), list(diameters))
    with_profiles = dem_prof is not None and model_prof_at is not None
    fig, axes = plt.subplots(1, 3 if with_profiles else 2, figsize=(14 if with_profiles else 9.5, 3.8))
    ax_y, ax_v = axes[0], axes[1]
    n = np.maximum(dem["n_seeds"].to_numpy(float), 1) if "n_seeds" in dem else np.ones(len(dem))
    every = fg._thin(len(dem))
    for k, s in enumerate(species):
        c = colours[s]
        se = dem[f"y_com_{s}_sd"].to_numpy() / np.sqrt(n) if f"y_com_{s}_sd" in dem else None
        ax_y.errorbar(dem["t"].to_numpy()[every], dem[f"y_com_{s}"].to_numpy()[every],
                      yerr=None if se is None else se[every], fmt=fg.MARKERS[k % len(fg.MARKERS)], ms=3.5,
                      mfc="none", color=c, lw=0.8, capsize=1.5, label=f"{s} DEM")
        ax_y.plot(model["t"], model[f"y_com_{s}"], color=c, lw=1.4, label=f"{s} model")
        if band is not None and f"y_com_{s}" in band:
            sd = np.interp(model["t"], band["t"], band[f"y_com_{s}"])
            ax_y.fill_between(model["t"], model[f"y_com_{s}"] - sd, model[f"y_com_{s}"] + sd, color=c, alpha=0.2, lw=0)
    se_v = dem["v_avg_sd"].to_numpy() / np.sqrt(n) if "v_avg_sd" in dem else None
    ax_v.errorbar(dem["t"].to_numpy()[every], dem["v_avg"].to_numpy()[every],
                  yerr=None if se_v is None else se_v[every], fmt="o", ms=3.5, mfc="none", color="black", lw=0.8,
                  capsize=1.5, label="DEM")
    ax_v.plot(model["t"], model["v_avg"], color="black", lw=1.4, label="model")
    if band is not None and "v_avg" in band:
        sd = np.interp(model["t"], band["t"], band["v_avg"])
        ax_v.fill_between(model["t"], model["v_avg"] - sd, model["v_avg"] + sd, color="black", alpha=0.15, lw=0)
    ax_y.set(xlabel=fg.LABEL_T, ylabel=r"$y_{com}/d_s$", title=title)
    ax_v.set(xlabel=fg.LABEL_T, ylabel=fg.LABEL_V)
    ax_y.legend(fontsize=7, ncol=2)
    ax_v.legend(fontsize=7)
    if with_profiles:
        _profile_panel(axes[2], species, colours, dem, dem_prof, model_prof_at, band_prof)
    fig.tight_layout()
    return fig


def _profile_panel(ax, species, colours, dem_ts, dem_prof, model_prof_at, band_prof) -> None:
    """f_i(y) at the last DEM profile time inside the DEM layer: DEM seed mean +- one standard
    error (symbols), the model at the same bins (line) +- its calibration band (shaded)."""
    t = float(dem_prof["t"].max())
    h = float(np.interp(t, dem_ts["t"], dem_ts["h"]))
    d = dem_prof[np.isclose(dem_prof["t"], t) & (dem_prof["y"] > 0) & (dem_prof["y"] < h)].sort_values("y")
    m = model_prof_at[np.isclose(model_prof_at["t"], t)].set_index("y").reindex(d["y"])
    b = (band_prof[np.isclose(band_prof["t"], t)].set_index("y").reindex(d["y"])
         if band_prof is not None else None)
    n = np.maximum(d["n_seeds"].to_numpy(float), 1) if "n_seeds" in d else np.ones(len(d))
    y = d["y"].to_numpy()
    for k, s in enumerate(species):
        c = colours[s]
        se = d[f"f_{s}_sd"].to_numpy() / np.sqrt(n) if f"f_{s}_sd" in d else None
        ax.errorbar(d[f"f_{s}"], y, xerr=se, fmt=fg.MARKERS[k % len(fg.MARKERS)], ms=3.5, mfc="none", color=c,
                    lw=0.8, capsize=1.5, label=f"{s} DEM")
        if f"f_{s}" in m:
            f = m[f"f_{s}"].to_numpy(float)
            ax.plot(f, y, color=c, lw=1.4, label=f"{s} model")
            if b is not None and f"f_{s}" in b:
                sd = b[f"f_{s}"].to_numpy(float)
                ax.fill_betweenx(y, f - sd, f + sd, color=c, alpha=0.2, lw=0)
    ax.set(xlabel=r"$f_i$", ylabel=r"$y/d_s$", xlim=(-0.02, 1.02), title=f"t = {t:g}")
    ax.legend(fontsize=7, ncol=2)


def worst_verdict(verdicts: Sequence[str]) -> str:
    """``deviates`` if any observable deviates, else ``set-up limited``, else ``inconclusive`` if
    any is, else ``agrees``."""
    for v in (DEVIATES, SETUP_LIMITED, INCONCLUSIVE):
        if v in verdicts:
            return v
    return AGREES


def _fmt(x) -> str:
    if isinstance(x, (float, np.floating)):
        return "" if not np.isfinite(x) else f"{x:.3g}"
    return html.escape(str(x))


def rule_text(alpha: float, power_: float) -> str:
    """The rule in one paragraph (HTML), as the page and the report state it."""
    return (
        "<p><b>The rule</b> (ASME V&amp;V 20; docs/verdicts.md). Each DEM seed's whole curve is one "
        "summary against the model (a time series: the time mean of model minus seed; a profile: the "
        "difference projected on the model's own change since t = 0). Comparison error <b>E</b> = model "
        "minus DEM, the seed mean of the summaries. Validation uncertainty <b>u_val</b> = "
        "sqrt(u_D<sup>2</sup> + u_input<sup>2</sup> + u_num<sup>2</sup>): the DEM seed standard error "
        "(n - 1 degrees of freedom), the calibration band, the solver's error at its grid; nothing else "
        "(set-up differences are rows of their own). t = E / u_val, Welch-Satterthwaite degrees of "
        f"freedom; the model error lies in E &plusmn; k u_val, k = t<sub>{1 - alpha / 2:g}</sub> "
        f"(level {alpha:g}). X: the smallest model error detected with power {power_:g} at that level. "
        "<b>deviates</b> where |t| &gt; k; <b>set-up limited</b> where a resolved set-up effect the DEM "
        "cannot be freed of applies (the effect beside it), and for v_avg and h where the run's base slips "
        "beyond the slip limit (its first bin over the surface velocity, beyond the no-slip model's); "
        "<b>inconclusive</b> with one seed or where X is above half the DEM signal (y_com, f_i: their "
        "change since t = 0; v_avg, phi_avg, h: their level); else <b>agrees within &plusmn;X</b>. "
        "The segregation is judged a second time with the same transport driven by the DEM's own flow "
        "(its measured v, phi and h): the pair of verdicts says whether the segregation closure or the "
        "rheology and coupling miss.</p>")


def _label(row) -> str:
    """A verdict's observable, with the model it judges where that is not the coupled one."""
    model = getattr(row, "model", COUPLED)
    return row.observable if not isinstance(model, str) or model == COUPLED else f"{row.observable} ({model})"


def _attribution_section(table: pd.DataFrame) -> str:
    found = attribution(table)
    if not len(found):
        return ""
    rows = "".join("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in r) + "</tr>"
                   for r in found.itertuples(index=False))
    return ("<h2>Which part is at fault</h2><p>The segregation judged twice: the coupled model, and the same "
            f"transport driven by the DEM's own flow ({KINEMATIC}: its measured v, phi and h). Their pair of "
            "verdicts on each segregation observable says where a miss comes from.</p><table id='attribution'><tr>"
            + "".join(f"<th>{h}</th>" for h in ("case", "observable", "coupled", KINEMATIC, "finding")) + "</tr>"
            + rows + "</table>")


def _mutation_section(mutations: pd.DataFrame | None) -> str:
    if mutations is None or not len(mutations):
        return "<h2>Injected model errors</h2><p>No case with several seeds: no mutation table.</p>"
    head = ["case", "model", "perturbation", "flipped to deviates", "not flipped (why)",
            "unperturbed agrees on synthetic DEM"]
    rows = []
    for (case, model, name), block in mutations.groupby(["case", "model", "perturbation"], sort=False):
        flipped = ", ".join(block.loc[block["flipped"].astype(bool), "observable"]) or "none"
        kept = "; ".join(f"{r.observable}: {r.why}" for r in block.itertuples() if not bool(r.flipped))
        null = ""
        if "null_agreement" in block and block["null_agreement"].notna().any():
            null = ", ".join(f"{r.observable} {100 * r.null_agreement:.1f} %" for r in block.itertuples()
                             if np.isfinite(r.null_agreement))
        rows.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in (case, model, name, flipped, kept, null))
                    + "</tr>")
    return ("<h2>Injected model errors</h2><p>The matched model rerun with a known error, judged against the "
            "same DEM (results/mutations.csv): a verdict that can fail flips where the observable responds "
            "by more than the error it can detect.</p><table id='mutations'><tr>"
            + "".join(f"<th>{h}</th>" for h in head) + "</tr>" + "".join(rows) + "</table>")


def verdict_html(table: pd.DataFrame, figures: Mapping[str, Sequence[str | Path]], title: str = "Verdicts",
                 mutations: pd.DataFrame | None = None, alpha: float | None = None,
                 power_: float | None = None) -> str:
    """A self-contained HTML page: the rule, a row per case (each observable's verdict with its
    E and +-X, coloured by the worst), linking to the case's figures embedded (base64 PNG)
    below, the set-up effects, the mutation table, then every column. ``alpha`` and ``power_``
    are the level and power the verdicts were judged at (config ``verdicts.significance``,
    ``verdicts.power``; default the config schema's)."""
    alpha = significance() if alpha is None else alpha
    power_ = power() if power_ is None else power_
    verdicts = table[table["kind"] == VERDICT_ROW] if "kind" in table else table
    setup = table[table["kind"] != VERDICT_ROW] if "kind" in table else table.iloc[:0]
    rows, sections = [], []
    for case, block in verdicts.groupby("case", sort=True):
        worst = worst_verdict(list(block["verdict"]))
        cells = " ".join(
            f'<span style="background:{COLOURS.get(r.verdict, "white")};padding:1px 4px;border-radius:3px" '
            f'title="{html.escape(str(r.note))}">{html.escape(_label(r))}: {r.verdict}'
            + ("" if not np.isfinite(r.u_val) else f" (E {r.E:.2g}, t {r.t:.2g}, X {r.detectable:.2g})")
            + "</span>" for r in block.itertuples())
        anchor = "case-" + "".join(ch if ch.isalnum() else "-" for ch in case)
        seeds = int(block["n_seeds"].max()) if "n_seeds" in block else 1
        slip = ""
        if "base_slip_fraction" in block and np.isfinite(block["base_slip_fraction"].iloc[0]):
            slip = (f'{100 * block["base_slip_fraction"].iloc[0]:.0f} % '
                    f'({100 * block["base_slip_excess"].iloc[0]:+.1f} % beyond the no-slip model)')
        rows.append(f'<tr style="background:{COLOURS.get(worst, "white")}"><td><a href="#{anchor}">'
                    f"{html.escape(case)}</a></td><td>{seeds}</td><td><b>{worst}</b></td><td>{cells}</td>"
                    f"<td>{slip}</td></tr>")
        images = "".join(
            f'<img style="max-width:100%" src="data:image/png;base64,{base64.b64encode(Path(p).read_bytes()).decode()}">'
            for p in figures.get(case, []))
        sections.append(f'<h3 id="{anchor}">{html.escape(case)}</h3>{images}')
    setup_rows = "".join(
        "<tr>" + "".join(f"<td>{_fmt(r[c])}</td>" for c in ("case", "setup_term", "observable", "setup_effect",
                                                             "setup_noise", "setup_seeds", "verdict", "setup_applies",
                                                             "note")) + "</tr>"
        # the effects measured here or carried here, and the cases free of them; not the rows
        # that only say an effect was measured elsewhere
        for _, r in setup.iterrows() if np.isfinite(r.get("setup_effect", np.nan)))
    columns = list(table.columns)
    full = "".join(
        f'<tr style="background:{COLOURS.get(r["verdict"], "white")}">' + "".join(f"<td>{_fmt(r[c])}</td>" for c in columns)
        + "</tr>" for _, r in table.iterrows())
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            "<style>body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse}"
            " td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}</style></head><body>"
            f"<h2>{html.escape(title)}</h2>" + rule_text(alpha, power_)
            + "<p>Hover a cell for its note (the interval, the detectable error as a share of the signal).</p>"
            "<table id='verdicts'><tr><th>case</th><th>DEM seeds</th><th>verdict</th><th>observables</th>"
            "<th>base slip: DEM v next to the base / surface velocity (max over t)</th></tr>"
            + "".join(rows) + "</table>"
            + "<h2>Set-up effects</h2><p>What freeing the DEM of a set-up difference changes in model minus DEM "
              "(measured with the model matched to every run); resolved: above its noise at the level with at "
              f"least 3 seeds a side.</p><table id='setup'><tr>"
            + "".join(f"<th>{h}</th>" for h in ("case", "term", "observable", "effect", "noise", "seeds", "status",
                                                 "applies", "note")) + "</tr>" + setup_rows + "</table>"
            + _attribution_section(verdicts)
            + _mutation_section(mutations)
            + "<h2>Figures</h2>" + "".join(sections)
            + "<h2>Every column</h2><table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in columns) + "</tr>"
            + full + "</table></body></html>")
