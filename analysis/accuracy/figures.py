"""Figures of the accuracy study: work-precision of the continuum solver, DEM scale and seed.

Style as :mod:`analysis.figures` (species colours by size rank, axes in d_s and
sqrt(d_s/g), PNG + PDF through :func:`analysis.figures.save`).
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from analysis.figures import LABEL_T, LABEL_V, LINESTYLES, MARKERS, plt, species_colours


LABEL_WALL = "wall time / s"
LABEL_ERR_YCOM = r"max$_{t,i}\,|y_{com,i} - y_{com,i}^{ref}|\,/\,d_s$"
LABEL_ERR_F = r"max$_{t,i}\int_0^1 |f_i - f_i^{ref}|\,d\xi$"


def work_precision_figure(table: pd.DataFrame, default: Mapping, orders: Mapping[str, float], title: str = ""):
    """Error against wall time, one line per grid (points: tolerances), and error against cells.

    ``table`` is :attr:`continuum.studies.WorkPrecision.table`; ``default`` its ``cells`` and
    ``rtol``; ``orders`` the observed orders in space (``err_ycom``, ``err_f``).
    """
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ok = table[np.isfinite(table["wall_time_s"])]
    cells = sorted(ok["cells"].unique())
    cmap = plt.get_cmap("viridis")
    for k, n in enumerate(cells):
        rows = ok[ok["cells"] == n].sort_values("rtol", ascending=False)
        colour = cmap(k / max(1, len(cells) - 1))
        for ax, col in zip(axes[:2], ("err_ycom", "err_f")):
            ax.plot(rows["wall_time_s"], rows[col], marker=MARKERS[k % len(MARKERS)], color=colour,
                    label=f"{n} cells (rtol {rows['rtol'].max():g} to {rows['rtol'].min():g})")
    marked = ok[ok["is_default"].astype(bool)]
    if "on_front" in ok:
        # the work-precision front (continuum.studies.work_precision_front): where the default should sit
        front = ok[ok["on_front"].astype(bool)].sort_values("wall_time_s")
        axes[0].plot(front["wall_time_s"], front["err_ycom"], "k--", lw=1.0, zorder=0, label="front (wall time, y_com)")
    for ax, col, label in zip(axes[:2], ("err_ycom", "err_f"), (LABEL_ERR_YCOM, LABEL_ERR_F)):
        if not marked.empty:
            ax.plot(marked["wall_time_s"], marked[col], "o", ms=16, mfc="none", mec="black", mew=1.8,
                    label=f"default: {default['cells']} cells, rtol {default['rtol']:g}")
        ax.set(xscale="log", yscale="log", xlabel=LABEL_WALL, ylabel=label)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.36, 0.0), ncol=3, fontsize=8, frameon=False)
    tight = ok[np.isclose(ok["rtol"], ok["rtol"].min())].sort_values("cells")
    ax = axes[2]
    for col, marker, name in (("err_ycom", "o", "y_com"), ("err_f", "s", "f")):
        ax.plot(tight["cells"], tight[col], marker=marker, label=f"{name}: observed order {orders.get(col, np.nan):.2f}")
    n = tight["cells"].to_numpy(dtype=float)
    if n.size:
        guide = tight["err_ycom"].iloc[0] * (n / n[0]) ** -2.0
        ax.plot(n, guide, "k:", label="slope -2")
    ax.set(xscale="log", yscale="log", xlabel="cells", ylabel="error at the tightest rtol")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def dem_scale_figure(species: Sequence[str], diameters: Sequence[float], runs: Mapping[str, pd.DataFrame]):
    """y_com(t) of every species and v_avg(t) for the small reference run and its variants.

    ``runs`` maps a label to a DEM ``timeseries.csv`` table; the first is the reference
    (symbols), the others lines (one line style each).
    """
    colours = species_colours(list(species), list(diameters))
    fig, (ax_y, ax_v) = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, (label, ts) in enumerate(runs.items()):
        style = {"ls": "none", "marker": "o", "ms": 3} if k == 0 else {"ls": LINESTYLES[(k - 1) % len(LINESTYLES)]}
        for s in species:
            ax_y.plot(ts["t"], ts[f"y_com_{s}"], color=colours[s], label=f"{s}, {label}", **style)
        ax_v.plot(ts["t"], ts["v_avg"], color="black", label=label, **style)
    ax_y.set(xlabel=LABEL_T, ylabel=r"$y_{com}/d_s$")
    ax_v.set(xlabel=LABEL_T, ylabel=LABEL_V)
    ax_y.legend(fontsize=7, ncol=2)
    ax_v.legend(fontsize=8)
    fig.tight_layout()
    return fig


def small_scale_figure(species: Sequence[str], diameters: Sequence[float],
                       differences: Mapping[str, pd.DataFrame], terms: Sequence[tuple[str, str, str]]):
    """The model-minus-DEM difference of y_com(t) (top) and v_avg(t) (bottom, relative) of each
    small-scale term's variant (lines) and its baseline (symbols), one column per term.

    ``differences`` maps a run label to :func:`analysis.accuracy.study.model_minus_dem`'s table;
    ``terms`` are ``(term, variant_label, baseline_label)``. The term is what moves between the
    symbols and the line of one colour.
    """
    colours = species_colours(list(species), list(diameters))
    fig, axes = plt.subplots(2, max(len(terms), 1), figsize=(4.2 * max(len(terms), 1), 6.4), squeeze=False)
    for k, (term, label, baseline) in enumerate(terms):
        ax_y, ax_v = axes[0, k], axes[1, k]
        for run, style in ((baseline, {"ls": "none", "marker": "o", "ms": 3}), (label, {"ls": "-"})):
            d = differences[run]
            t = d.index.to_numpy(dtype=float)
            for s in species:
                ax_y.plot(t, d[f"y_com_{s}"], color=colours[s], label=f"{s}, {run}", **style)
            ax_v.plot(t, d["v_avg"] / d["dem_v_avg"], color="black", label=run, **style)
        ax_y.axhline(0, color="grey", lw=0.5)
        ax_v.axhline(0, color="grey", lw=0.5)
        ax_y.set(title=term.replace("_", " "), xlabel=LABEL_T, ylabel=r"$(y_{com}^{model} - y_{com}^{DEM})/d_s$")
        ax_v.set(xlabel=LABEL_T, ylabel=r"$(v_{avg}^{model} - v_{avg}^{DEM})/v_{avg}^{DEM}$")
        ax_y.legend(fontsize=6, ncol=2)
        ax_v.legend(fontsize=7)
    fig.tight_layout()
    return fig


def base_study_figure(table: pd.DataFrame, slip_limit: float):
    """The base study (:func:`analysis.accuracy.study.base_study`) against base kind: the slip the
    no-slip model leaves out (left, with the limit), the DEM's flow speed against its own base's
    (middle) and the model-vs-DEM v_avg difference (right); one colour per scene, the scene's own
    base filled, the other bases open; error bars: the seed noise, where there are seeds."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    kinds = sorted({(r.base_d, r.base_layers) for r in table.itertuples()})
    x_of = {k: i for i, k in enumerate(kinds)}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (scene, rows) in enumerate(table.groupby("scene", sort=False)):
        c = colours[k % len(colours)]
        x = np.array([x_of[(r.base_d, r.base_layers)] for r in rows.itertuples()]) + 0.08 * (k - 1.5)
        own = rows["own_base"].to_numpy(dtype=bool)
        # one-sigma seed noise (NaN, no bar, with one seed); the speed's relative to the own base's
        noise = {"slip_excess": rows["slip_excess_noise"].to_numpy(dtype=float),
                 "v_avg_dem_change": (rows["v_avg_dem_noise"] / rows.loc[own, "v_avg_dem"].iloc[0]).to_numpy(dtype=float)}
        for ax, col in zip(axes, ("slip_excess", "v_avg_dem_change", "v_avg_rel")):
            err = noise.get(col)
            for mask, extra in ((own, {"label": scene}), (~own, {"mfc": "none"})):
                ax.errorbar(x[mask], rows[col].to_numpy()[mask], yerr=None if err is None else err[mask],
                            fmt=MARKERS[k % len(MARKERS)], color=c, capsize=2, **extra)
    axes[0].axhline(slip_limit, color="k", ls="--", lw=0.8, label=f"limit {slip_limit:g}")
    labels = [f"d = {d:g} d_s\n{n:g} layer(s)" for d, n in kinds]
    for ax, ylabel in zip(axes, (r"slip excess $(v(y_1)/v_{surface})_{DEM} - (\ldots)_{model}$",
                                 r"$\bar v_{avg}^{DEM}/\bar v_{avg}^{DEM,\,own\ base} - 1$",
                                 r"RMS$(v_{avg}^{model} - v_{avg}^{DEM})/$RMS$(v_{avg}^{DEM})$")):
        ax.set_xticks(range(len(kinds)), labels, fontsize=7)
        ax.set(xlabel="base: sphere diameter, thickness", ylabel=ylabel)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    return fig
