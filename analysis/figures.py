"""Figures in the paper's style: DEM as symbols, model as lines of the same colour per species.

One colour per species in every figure, by size rank as in the paper: the largest blue,
the smallest (olive) green, the medium red (further middle sizes purple, orange, brown);
the frozen base black. Axes in the paper's units: ``y/d_s``, ``t (d_s/g)^{1/2}``,
``v (g d_s)^{1/2}``. Where several DEM seeds ran, symbols carry error bars of one seed
standard deviation (``<col>_sd``). :func:`save` writes PNG (the report's) and, on request, PDF or SVG
(papers).
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402

from analysis.compare import nearest_time  # noqa: E402
from continuum.closures import net_upward_force  # noqa: E402  (the model's closure, not a copy of it)

LARGE, SMALL = "#1f4fbf", "#4d8c00"
MIDDLE = ("#d62728", "#8e44ad", "#ff7f0e", "#8c564b", "#17becf")
BASE = "black"
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "*")
LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)))
LABEL_Y = r"$y/d_s$"
LABEL_T = r"$t\,/\,(d_s/g)^{1/2}$"
LABEL_V = r"$v_{avg}\,/\,(g d_s)^{1/2}$"
#: titles at the top of their axes: matplotlib's automatic placement (y=None) measures every
#: axes' x ticks to clear any on top, which these figures never have; fixed, the pixels are the
#: same and a many-panel figure costs less CPU (about a tenth for reduced-quat's three,
#: benchmarks/figure_cost.py alternating with the code before)
TITLE_Y = 1.0


def species_colours(species: Sequence[str], diameters: Sequence[float]) -> dict[str, str]:
    """Colour of each species by size rank (largest blue, smallest green, middle red, ...)."""
    order = sorted(range(len(species)), key=lambda i: -diameters[i])
    out = {}
    for rank, i in enumerate(order):
        if len(species) == 1 or rank == 0:
            out[species[i]] = LARGE
        elif rank == len(species) - 1:
            out[species[i]] = SMALL
        else:
            out[species[i]] = MIDDLE[(rank - 1) % len(MIDDLE)]
    return out


def run_type_colours(info) -> dict[int, str]:
    """Colour of each atom type of a DEM run (``analysis.dem.runs.RunInfo``): its species'
    colour (:func:`species_colours`), the base's :data:`BASE`."""
    colours = species_colours(list(info.species), list(info.diameters))
    out = {t: colours[n] for n, t in zip(info.species, info.types)}
    out[info.base_type] = BASE
    return out


def save(fig, stem: str | Path, formats: Sequence[str] = ("png", "pdf"), dpi: int = 200,
         crop: bool = True) -> list[Path]:
    """Save ``fig`` as ``stem.png`` and ``stem.pdf``; close it; return the paths.

    ``crop``: trim the margins to the drawn content (``bbox_inches="tight"``), which costs
    one more full draw of the figure; a figure laid out by ``tight_layout`` already fills
    its canvas (margins of about 0.15 in), so many-panel figures skip it (a third of their
    cost: 18 panels, 3.8 s instead of 6.9 s of CPU on the loaded 2-core machine).
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = stem.parent / f"{stem.name}.{fmt}"   # not with_suffix: case names hold dots
        # through a temporary sibling: a failed draw leaves no half-written figure
        tmp = path.with_name(f".{path.name}.tmp")
        try:
            # zlib level 1: a quarter less CPU per figure than Pillow's default 6, files ~30 % larger
            options = {"pil_kwargs": {"compress_level": 1}} if fmt == "png" else {}
            fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight" if crop else None, **options)
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)
        paths.append(path)
    plt.close(fig)
    return paths


def fixed_layout(fig, left: float = 0.8, right: float = 0.15, bottom: float = 0.55, top: float = 0.35,
                 wspace: float = 0.7, hspace: float = 0.85):
    """Lay out a figure's grid of panels with margins and gaps in inches.

    What ``tight_layout`` finds for these panels (tick labels, one axis label, a title per
    panel), without its extra draw of the whole figure: that draw was a third of the
    many-panel figures' cost (reduced-quat: 48 panels of profiles, 16.5 s of CPU with
    ``tight_layout``, 10.8 s without). ``left`` leaves room for a two-line y label.
    """
    width, height = fig.get_size_inches()
    nrows, ncols = fig.axes[0].get_subplotspec().get_gridspec().get_geometry()
    panel_w = (width - left - right - (ncols - 1) * wspace) / ncols
    panel_h = (height - bottom - top - (nrows - 1) * hspace) / nrows
    fig.subplots_adjust(left=left / width, right=1.0 - right / width, bottom=bottom / height,
                        top=1.0 - top / height, wspace=wspace / panel_w, hspace=hspace / panel_h)


def _times(table: pd.DataFrame | None) -> list[float]:
    return [] if table is None or table.empty else sorted(table["t"].unique())


def _pick(table: pd.DataFrame, t: float, exact: bool = False) -> pd.DataFrame:
    """Rows of the time nearest ``t`` (``exact``: only if that time is ``t``; else empty)."""
    tk = nearest_time(table, t)
    if exact and not np.isclose(tk, t, rtol=1e-6, atol=1e-9):
        return table.iloc[:0]
    return table[np.isclose(table["t"], tk)].sort_values("y")


def _thin(n: int, target: int = 40) -> slice:
    return slice(None, None, max(1, n // target))


def draw_profiles(axes, species: Sequence[str], diameters: Sequence[float], dem: pd.DataFrame | None = None,
                  model: pd.DataFrame | None = None, times: Sequence[float] | None = None) -> None:
    """``f_i(y)`` at several times onto ``axes``, one axes per species."""
    colours = species_colours(species, diameters)
    times = list(times) if times is not None else (_times(dem) or _times(model))
    for ax, s in zip(axes, species):
        c = colours[s]
        for k, t in enumerate(times):
            if dem is not None and not dem.empty:
                rows = _pick(dem, t)
                xerr = rows.get(f"f_{s}_sd")
                ax.errorbar(rows[f"f_{s}"], rows["y"], xerr=xerr, fmt=MARKERS[k % len(MARKERS)], color=c,
                            mfc="none", ms=4, lw=0.8, elinewidth=0.6, label=f"DEM t = {t:g}")
            if model is not None and not model.empty:
                rows = _pick(model, t, exact=True)
                ax.plot(rows[f"f_{s}"], rows["y"], ls=LINESTYLES[k % len(LINESTYLES)], color=c, lw=1.3,
                        label=f"model t = {t:g}")
        ax.set_xlabel(rf"$f_{{{s}}}$")
        ax.set_xlim(-0.02, 1.02)
        ax.set_title(s, color=c, y=TITLE_Y)
    axes[0].set_ylabel(LABEL_Y)
    axes[len(species) - 1].legend(fontsize=6, loc="best")


def profiles_figure(species: Sequence[str], diameters: Sequence[float], dem: pd.DataFrame | None = None,
                    model: pd.DataFrame | None = None, times: Sequence[float] | None = None):
    """``f_i(y)`` at several times, one panel per species (paper figs. 3 and 5)."""
    fig, axes = plt.subplots(1, len(species), figsize=(3.2 * len(species), 3.4), sharey=True, squeeze=False)
    draw_profiles(axes[0], species, diameters, dem, model, times)
    fig.tight_layout()
    return fig


def draw_ycom(ax, species: Sequence[str], diameters: Sequence[float], dem: pd.DataFrame | None = None,
              model: pd.DataFrame | None = None, model_dashed: pd.DataFrame | None = None,
              symbol_label: str = "DEM", line_label: str = "model", title: str | None = None) -> None:
    """``y_com,i(t)`` onto ``ax``: ``dem`` as symbols, ``model`` as lines, ``model_dashed`` dashed."""
    colours = species_colours(species, diameters)
    for s in species:
        c = colours[s]
        if dem is not None and not dem.empty:
            sl = _thin(len(dem))
            ax.errorbar(dem["t"][sl], dem[f"y_com_{s}"][sl], yerr=dem.get(f"y_com_{s}_sd", pd.Series())[sl]
                        if f"y_com_{s}_sd" in dem else None, fmt="o", mfc="none", ms=4, color=c, lw=0.8,
                        elinewidth=0.6, label=f"{s} {symbol_label}")
        if model is not None and not model.empty:
            ax.plot(model["t"], model[f"y_com_{s}"], "-", color=c, lw=1.4, label=f"{s} {line_label}")
        if model_dashed is not None and not model_dashed.empty:
            ax.plot(model_dashed["t"], model_dashed[f"y_com_{s}"], "--", color=c, lw=1.2)
    ax.set_xlabel(LABEL_T)
    ax.set_ylabel(r"$y_{com}/d_s$")
    if title:
        ax.set_title(title, fontsize=8, y=TITLE_Y)
    ax.legend(fontsize=6, ncol=2)


def ycom_figure(species: Sequence[str], diameters: Sequence[float], dem: pd.DataFrame | None = None,
                model: pd.DataFrame | None = None, model_dashed: pd.DataFrame | None = None,
                symbol_label: str = "DEM", line_label: str = "model", title: str | None = None):
    """``y_com,i(t)`` (paper figs. 4a, 6, 8, 9-11); ``model_dashed``: e.g. a restarted model.

    ``dem`` is drawn as symbols and ``model`` as lines; the labels name them when the two are
    something else (e.g. two model formulations in a consistency check).
    """
    fig, ax = plt.subplots(figsize=(4.2, 3.4))
    draw_ycom(ax, species, diameters, dem, model, model_dashed, symbol_label, line_label, title)
    fig.tight_layout()
    return fig


def draw_vavg(ax, dem: pd.DataFrame | None = None, model: pd.DataFrame | None = None,
              title: str | None = None) -> None:
    """``v_avg(t)`` onto ``ax`` with ``phi_avg(t)`` in an inset."""
    inset = ax.inset_axes([0.5, 0.12, 0.45, 0.38])
    for table, is_dem in ((dem, True), (model, False)):
        if table is None or table.empty:
            continue
        for a, col in ((ax, "v_avg"), (inset, "phi_avg")):
            if is_dem:
                sl = _thin(len(table))
                a.errorbar(table["t"][sl], table[col][sl], yerr=table[f"{col}_sd"][sl] if f"{col}_sd" in table else None,
                           fmt="o", mfc="none", ms=3.5 if a is ax else 2.5, color="k", lw=0.8, elinewidth=0.6,
                           label="DEM")
            else:
                a.plot(table["t"], table[col], "-", color="k", lw=1.3, label="model")
    ax.set_xlabel(LABEL_T)
    ax.set_ylabel(LABEL_V)
    inset.set_ylabel(r"$\phi_{avg}$", fontsize=7)
    inset.tick_params(labelsize=6)
    if title:
        ax.set_title(title, fontsize=8, y=TITLE_Y)
    ax.legend(fontsize=7, loc="upper left")


def vavg_figure(dem: pd.DataFrame | None = None, model: pd.DataFrame | None = None):
    """``v_avg(t)`` with ``phi_avg(t)`` in an inset (paper figs. 4b, 9e-f, 10c-d)."""
    fig, ax = plt.subplots(figsize=(4.2, 3.4))
    draw_vavg(ax, dem, model)
    fig.tight_layout()
    return fig


def _panel_grid(n: int, width: float = 4.2, height: float = 3.4, max_columns: int = 3):
    """A figure with ``n`` panels in rows of up to ``max_columns``; the spare axes hidden."""
    ncols = min(n, max_columns)
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows), squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def case_panel(scene, timeseries: pd.DataFrame, profiles: pd.DataFrame) -> dict:
    """One model-only case as :func:`cases_figure` (and the overlays) take it: its name,
    species, diameters and fractions with the model's tables (in memory: the overlays compare
    beyond the CSV's 8 digits)."""
    return {"name": scene.name, "species": scene.species_names, "diameters": scene.diameters,
            "fractions": scene.fractions, "timeseries": timeseries, "profiles": profiles}


def cases_figure(kind: str, cases: Sequence[Mapping]):
    """The model-only cases of one scene file side by side, one panel (row for profiles) per case.

    ``kind``: ``ycom``, ``vavg`` or ``profiles``. Each case is a mapping with ``name``,
    ``species``, ``diameters``, ``timeseries`` and ``profiles`` (the model's tables).
    """
    if kind == "profiles":
        ncols = max(len(c["species"]) for c in cases)
        fig, axes = plt.subplots(len(cases), ncols, figsize=(3.2 * ncols, 3.4 * len(cases)), squeeze=False)
        for row, case in zip(axes, cases):
            n = len(case["species"])
            draw_profiles(row[:n], case["species"], case["diameters"], model=case["profiles"])
            row[0].set_ylabel(f"{case['name']}\n{LABEL_Y}", fontsize=8)
            for ax in row[n:]:
                ax.set_visible(False)
    elif kind in ("ycom", "vavg"):
        fig, axes = _panel_grid(len(cases))
        for ax, case in zip(axes, cases):
            if kind == "ycom":
                draw_ycom(ax, case["species"], case["diameters"], model=case["timeseries"], title=case["name"])
            else:
                draw_vavg(ax, model=case["timeseries"], title=case["name"])
    else:
        raise ValueError(f"unknown kind '{kind}': use ycom, vavg or profiles")
    fixed_layout(fig)
    return fig


def overlays_figure(pairs: Sequence[Mapping]):
    """Consistency checks: per pair, y_com(t) of two formulations (lines: first, symbols: second).

    Each pair: ``label`` (its title), ``names`` (two case names), ``legend`` (their labels:
    the scene file's ``overlays[].legend``), ``species``, ``diameters`` (those in both),
    ``first``, ``second`` (timeseries), ``worst`` (largest |dy_com| over time and species).
    """
    fig, axes = _panel_grid(len(pairs))
    for ax, pair in zip(axes, pairs):
        line_label, symbol_label = pair["legend"]
        draw_ycom(ax, pair["species"], pair["diameters"], dem=pair["second"], model=pair["first"],
                  symbol_label=symbol_label, line_label=line_label,
                  title=f"{pair['label']}: max $|\\Delta y_{{com}}|$ = {pair['worst']:.1e}")
    fixed_layout(fig)
    return fig


def phi_profiles_figure(dem: pd.DataFrame | None = None, model: pd.DataFrame | None = None,
                        times: Sequence[float] | None = None):
    """Solid fraction ``phi(y)`` at several times (paper fig. 12)."""
    times = list(times) if times is not None else (_times(dem) or _times(model))
    cmap = plt.get_cmap("viridis")
    fig, ax = plt.subplots(figsize=(3.6, 3.6))
    for k, t in enumerate(times):
        c = cmap(k / max(1, len(times) - 1))
        if dem is not None and not dem.empty:
            rows = _pick(dem, t)
            ax.errorbar(rows["phi"], rows["y"], xerr=rows.get("phi_sd"), fmt=MARKERS[k % len(MARKERS)], mfc="none",
                        ms=3.5, color=c, lw=0.8, elinewidth=0.6, label=f"DEM t = {t:g}")
        if model is not None and not model.empty:
            rows = _pick(model, t, exact=True)
            ax.plot(rows["phi"], rows["y"], "-", color=c, lw=1.2, label=f"model t = {t:g}")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(LABEL_Y)
    ax.legend(fontsize=6)
    fig.tight_layout()
    return fig


def alpha_map(diameters: Sequence[float], phi: float, params: Mapping[str, float], species_index: int,
              n: int = 201) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``alpha_i(f_L, f_S)`` of a ternary on an ``n x n`` grid (NaN where ``f_L + f_S > 1``).

    ``f_L`` is the fraction of the largest species, ``f_S`` of the smallest, the third is
    ``1 - f_L - f_S``. Uses ``continuum.closures.net_upward_force``.
    """
    if len(diameters) != 3:
        raise ValueError(f"the alpha map is for ternary mixtures, got {len(diameters)} species")
    large, small = int(np.argmax(diameters)), int(np.argmin(diameters))
    middle = 3 - large - small
    fl, fs = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="xy")
    f = np.zeros((3, n, n))
    f[large], f[small] = fl, fs
    f[middle] = np.clip(1.0 - fl - fs, 0.0, 1.0)
    alpha = np.asarray(net_upward_force(f, list(diameters), phi, params))[species_index]
    alpha = np.where(fl + fs <= 1.0 + 1e-12, alpha, np.nan)
    return fl, fs, alpha


def alpha_map_figure(diameters: Sequence[float], phi: float, params: Mapping[str, float], species_index: int,
                     name: str = "M", n: int = 201, points: Sequence[tuple[float, float]] = ()):
    """Map of ``alpha_M(f_L, f_S)`` with its zero contour and ``f_L + f_S = 1`` (paper fig. 7)."""
    fl, fs, alpha = alpha_map(diameters, phi, params, species_index, n)
    fig, ax = plt.subplots(figsize=(4.4, 3.8))
    ax.fill_between([0, 1], [1, 0], [1, 1], color="0.85", zorder=0)
    lim = np.nanmax(np.abs(alpha))
    mesh = ax.pcolormesh(fl, fs, alpha, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
    ax.contour(fl, fs, alpha, levels=[0.0], colors="k", linewidths=1.4)
    ax.plot([0, 1], [1, 0], "k--", lw=1)
    for pl, ps in points:
        ax.plot(pl, ps, "ko", ms=3)
    ax.text(0.62, 0.82, r"$f_L + f_S > 1$", fontsize=8)
    fig.colorbar(mesh, ax=ax, label=rf"$\alpha_{{{name}}}$")
    ax.set_xlabel(r"$f_L$")
    ax.set_ylabel(r"$f_S$")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    fig.tight_layout()
    return fig


def spanwise_profiles_figure(species: Sequence[str], diameters: Sequence[float], slices: pd.DataFrame,
                             t: float, z_values: Sequence[float] | None = None):
    """``f_i(y)`` in several spanwise slices at one time, a panel per species (paper fig. 14d-f)."""
    colours = species_colours(species, diameters)
    rows_t = slices[np.isclose(slices["t"], _pick(slices, t)["t"].iloc[0])]
    zs = sorted(rows_t["z"].unique()) if z_values is None else list(z_values)
    fig, axes = plt.subplots(1, len(species), figsize=(3.2 * len(species), 3.4), sharey=True, squeeze=False)
    for ax, s in zip(axes[0], species):
        for k, z in enumerate(zs):
            zz = rows_t["z"].unique()[np.argmin(np.abs(rows_t["z"].unique() - z))]
            r = rows_t[np.isclose(rows_t["z"], zz)].sort_values("y")
            ax.plot(r[f"f_{s}"], r["y"], ls=LINESTYLES[k % len(LINESTYLES)], marker=MARKERS[k % len(MARKERS)],
                    mfc="none", ms=3, lw=1, color=colours[s], label=rf"$z = {zz:.3g}\,d_s$")
        ax.set_xlabel(rf"$f_{{{s}}}$")
        ax.set_xlim(-0.02, 1.02)
        ax.set_title(f"{s}, t = {t:g}", color=colours[s], y=TITLE_Y)
    axes[0][0].set_ylabel(LABEL_Y)
    axes[0][-1].legend(fontsize=6)
    fig.tight_layout()
    return fig


def spanwise_map_figure(species: Sequence[str], diameters: Sequence[float], grid: pd.DataFrame, t: float):
    """Maps ``f_i(z, y)`` at one time, a panel per species (white to the species colour)."""
    colours = species_colours(species, diameters)
    rows = grid[np.isclose(grid["t"], _pick(grid, t)["t"].iloc[0])]
    zs, ys = np.sort(rows["z"].unique()), np.sort(rows["y"].unique())
    fig, axes = plt.subplots(1, len(species), figsize=(3.4 * len(species), 3.0), sharey=True, squeeze=False)
    for ax, s in zip(axes[0], species):
        table = rows.pivot_table(index="y", columns="z", values=f"f_{s}", dropna=False).reindex(index=ys, columns=zs)
        cmap = LinearSegmentedColormap.from_list(s, ["white", colours[s]])
        mesh = ax.pcolormesh(zs, ys, table.to_numpy(), cmap=cmap, vmin=0, vmax=1, shading="nearest")
        fig.colorbar(mesh, ax=ax, label=rf"$f_{{{s}}}$")
        ax.set_xlabel(r"$z/d_s$")
        ax.set_title(f"t = {t:g}", y=TITLE_Y)
    axes[0][0].set_ylabel(LABEL_Y)
    fig.tight_layout()
    return fig


def draw_particles(ax, h: np.ndarray, v: np.ndarray, depth: np.ndarray, d: np.ndarray, colours: Sequence[str]):
    """Circles of diameter ``d`` at ``(h, v)`` in data units, nearest (largest ``depth``) on top."""
    order = np.argsort(depth)
    coll = EllipseCollection(d[order], d[order], np.zeros(order.size), units="xy",
                             offsets=np.column_stack([h[order], v[order]]), offset_transform=ax.transData,
                             facecolors=np.asarray(colours, dtype=object)[order], edgecolors="k", linewidths=0.15)
    ax.add_collection(coll)
    ax.set_aspect("equal")


def snapshot_panel(ax, frame, type_colours: Mapping[int, str], base_surface_y: float = 0.0, view: str = "side",
                   z_centre: float | None = None, z_width: float | None = None, title: str = ""):
    """One DEM snapshot: ``view="side"`` looks along the flow (z horizontal, all particles);
    ``view="slice"`` shows the x-y plane of the particles whose centres lie in a spanwise
    slice ``|z - z_centre| <= z_width / 2``."""
    typ = frame["type"].astype(int)
    x, y, z, d = frame["x"], frame["y"] - base_surface_y, frame["z"], 2.0 * frame["radius"]
    colours = np.array([type_colours.get(t, "0.6") for t in typ], dtype=object)
    if view == "side":
        draw_particles(ax, z, y, x, d, colours)
        ax.set_xlim(frame.box[2])
        ax.set_xlabel(r"$z/d_s$")
    elif view == "slice":
        lz = frame.lengths[2]
        dz = (z - z_centre + 0.5 * lz) % lz - 0.5 * lz
        sel = np.abs(dz) <= 0.5 * z_width
        draw_particles(ax, x[sel], y[sel], -np.abs(dz[sel]), d[sel], colours[sel])
        ax.set_xlim(frame.box[0])
        ax.set_xlabel(r"$x/d_s$")
    else:
        raise ValueError(f"unknown view '{view}' (side or slice)")
    top = float(np.max(y + 0.5 * d)) if y.size else 1.0
    ax.set_ylim(float(np.min(y - 0.5 * d)) if y.size else 0.0, top + 0.5)
    ax.set_ylabel(LABEL_Y)
    ax.set_title(title, fontsize=8, y=TITLE_Y)


def snapshots_figure(frames: Sequence, titles: Sequence[str], type_colours: Mapping[int, str],
                     base_surface_y: float = 0.0, view: str = "side", z_centres: Sequence[float] | None = None,
                     z_width: float | None = None):
    """A row of snapshots (e.g. initial state, during segregation, end); with ``view="slice"``
    and one frame, one panel per slice centre in ``z_centres`` (paper fig. 14a-c)."""
    if view == "slice" and z_centres is not None:
        panels = [(frames[0], f"{titles[0]}, z = {zc:g}", zc) for zc in z_centres]
    else:
        panels = [(f, ti, None) for f, ti in zip(frames, titles)]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.3 * len(panels), 3.4), squeeze=False)
    for ax, (frame, title, zc) in zip(axes[0], panels):
        snapshot_panel(ax, frame, type_colours, base_surface_y, view=view, z_centre=zc, z_width=z_width, title=title)
    fig.tight_layout()
    return fig
