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
from .rules import AGREES, DEVIATES, INCONCLUSIVE, z_threshold

COLOURS = {AGREES: "#c8e6c9", DEVIATES: "#ffcdd2", INCONCLUSIVE: "#fff3c4"}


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
    """``deviates`` if any observable deviates, else ``inconclusive`` if any is, else ``agrees``."""
    for v in (DEVIATES, INCONCLUSIVE):
        if v in verdicts:
            return v
    return AGREES


def _fmt(x) -> str:
    if isinstance(x, (float, np.floating)):
        return "" if not np.isfinite(x) else f"{x:.3g}"
    return html.escape(str(x))


def verdict_html(table: pd.DataFrame, figures: Mapping[str, Sequence[str | Path]], title: str = "Verdicts",
                 threshold: float | None = None) -> str:
    """A self-contained HTML page: a row per case (observables, verdict each, coloured by the
    worst), linking to the case's figures embedded (base64 PNG) below, then the full table.
    ``threshold`` is the z the verdicts were judged at (config ``verdicts.z_threshold``;
    default the config schema's, :func:`analysis.verdicts.rules.z_threshold`)."""
    threshold = z_threshold() if threshold is None else threshold
    rows, sections = [], []
    for case, block in table.groupby("case", sort=True):
        worst = worst_verdict(list(block["verdict"]))
        cells = " ".join(
            f'<span style="background:{COLOURS[r.verdict]};padding:1px 4px;border-radius:3px" '
            f'title="{html.escape(str(r.note))}">{html.escape(r.observable)}: {r.verdict}'
            f'{"" if not np.isfinite(r.z) else f" (z {r.z:.2g})"}</span>'
            for r in block.itertuples())
        anchor = "case-" + "".join(ch if ch.isalnum() else "-" for ch in case)
        seeds = int(block["n_seeds"].max()) if "n_seeds" in block else 1
        slip = ""
        if "base_slip_fraction" in block and np.isfinite(block["base_slip_fraction"].iloc[0]):
            slip = (f'{100 * block["base_slip_fraction"].iloc[0]:.0f} % '
                    f'(+{100 * block["base_slip_excess"].iloc[0]:.0f} % over no slip)')
        rows.append(f'<tr style="background:{COLOURS[worst]}"><td><a href="#{anchor}">{html.escape(case)}</a></td>'
                    f"<td>{seeds}</td><td><b>{worst}</b></td><td>{cells}</td><td>{slip}</td></tr>")
        images = "".join(
            f'<img style="max-width:100%" src="data:image/png;base64,{base64.b64encode(Path(p).read_bytes()).decode()}">'
            for p in figures.get(case, []))
        sections.append(f'<h3 id="{anchor}">{html.escape(case)}</h3>{images}')
    columns = list(table.columns)
    full = "".join(
        f'<tr style="background:{COLOURS.get(r["verdict"], "white")}">' + "".join(f"<td>{_fmt(r[c])}</td>" for c in columns)
        + "</tr>" for _, r in table.iterrows())
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            "<style>body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse}"
            " td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}</style></head><body>"
            f"<h2>{html.escape(title)}</h2>"
            "<p>Model minus DEM against the combined one-sigma budget (DEM seed standard error, "
            "calibration band, small-scale terms of box, depth and start-up shear, and where the DEM "
            "slips at its base the change a rougher base makes): "
            f"<b>agrees</b> z &le; {threshold:g}, <b>deviates</b> z &gt; {threshold:g} "
            "(largest term named), <b>inconclusive</b> where the DEM signal is not above twice its "
            "uncertainty or no uncertainty was measured. Hover a cell for its note.</p>"
            "<table id='verdicts'><tr><th>case</th><th>DEM seeds</th><th>verdict</th><th>observables</th>"
            "<th>base slip: DEM v next to the base / v_avg (max over t)</th></tr>"
            + "".join(rows) + "</table>"
            + "<h2>Figures</h2>" + "".join(sections)
            + "<h2>Every term</h2><table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in columns) + "</tr>"
            + full + "</table></body></html>")
