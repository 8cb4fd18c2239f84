"""Figures of the calibration: mu(I) and phi(I) data with the fitted curves, P/sigma_yy, the binary fit."""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from continuum.closures import mu_of_I, phi_of_I

from analysis.compare import nearest_time
from analysis.figures import plt, species_colours


def _bulk(profiles: pd.DataFrame) -> pd.DataFrame:
    return profiles[profiles["bulk"].astype(bool)]


def mu_I_figure(cases: Sequence[tuple[Mapping, pd.DataFrame]], fit: Mapping):
    """Bulk bins' mu = |tau|/P against I per angle (steady: filled; rejected: open), and the fit."""
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    cmap = plt.get_cmap("viridis")
    thetas = sorted(s["theta"] for s, _ in cases)
    I_max = 0.0
    for summary, prof in sorted(cases, key=lambda c: c[0]["theta"]):
        b = _bulk(prof)
        colour = cmap(thetas.index(summary["theta"]) / max(1, len(thetas) - 1))
        steady = summary["state"] == "steady"
        ax.plot(b["I"], b["mu"], "o", ms=4, color=colour, mfc=colour if steady else "none",
                label=f"{summary['theta']:g} deg" + ("" if steady else f" ({summary['state']})"))
        if steady:
            I_max = max(I_max, float(b["I"].max()))
    v, sd = fit["values"], fit["sd"]
    I = np.linspace(1e-3, 1.5 * max(I_max, 0.1), 200)
    ax.plot(I, mu_of_I(I, v["mu_s"], v["mu_m"], v["I0"]), "k-",
            label=(f"fit: mu_s = {v['mu_s']:.3f}$\\pm${sd['mu_s']:.3f}, mu_m = {v['mu_m']:.3f}$\\pm${sd['mu_m']:.3f},\n"
                   f"I0 = {v['I0']:.3f}$\\pm${sd['I0']:.3f} (rms {fit['rms_residual']:.3g})"))
    ax.set_xlabel("I = $\\dot\\gamma$ d / $\\sqrt{P/\\rho_p}$")
    ax.set_ylabel("$\\mu = |\\tau|/P$")
    ax.legend(fontsize=6.5, loc="lower right")
    ax.set_title("DEM bulk (monodisperse chutes): $\\mu(I)$", fontsize=9)
    return fig


def phi_I_figure(cases: Sequence[tuple[Mapping, pd.DataFrame]], fit_phi: Mapping, fit_a: Mapping):
    """phi against I with the dilatancy fit; P/sigma_yy against tan(theta) with the fit of a."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8.4, 3.4))
    I_all = []
    for summary, prof in sorted(cases, key=lambda c: c[0]["theta"]):
        if summary["state"] != "steady":
            continue
        b = _bulk(prof)
        ax1.plot(b["I"], b["phi"], "o", ms=3.5, label=f"{summary['theta']:g} deg")
        I_all += list(b["I"])
    v, sd = fit_phi["values"], fit_phi["sd"]
    I = np.linspace(0, 1.2 * max(I_all or [0.5]), 50)
    ax1.plot(I, phi_of_I(I, v["phi_max"], v["beta"]), "k-",
             label=f"phi_max = {v['phi_max']:.4f}$\\pm${sd['phi_max']:.4f}\nbeta = {v['beta']:.3f}$\\pm${sd['beta']:.3f}")
    ax1.set_xlabel("I")
    ax1.set_ylabel("$\\phi$")
    ax1.legend(fontsize=6.5)
    steady = [s for s, _ in cases if s["state"] == "steady"]
    tan = np.array([s["tan_theta"] for s in steady])
    ax2.errorbar(tan, [s["P_over_sigma_yy"] for s in steady], yerr=[s["P_over_sigma_yy_sd"] for s in steady],
                 fmt="o", label="DEM bulk (bin sd)")
    ax2.plot(tan, [s["tau_over_sigma_yy"] / s["tan_theta"] for s in steady], "s", mfc="none",
             label="$\\tau/\\sigma_{yy}$ / tan$\\theta$ (momentum check)")
    t = np.linspace(tan.min() * 0.97, tan.max() * 1.03, 20) if tan.size else np.array([0.3, 0.5])
    a, sa = fit_a["values"]["a"], fit_a["sd"]["a"]
    ax2.plot(t, 1 - a * t, "k-", label=f"1 - a tan$\\theta$, a = {a:.3f}$\\pm${sa:.3f}")
    ax2.set_xlabel("tan$\\theta$")
    ax2.set_ylabel("P / $\\sigma_{yy}$")
    ax2.legend(fontsize=6.5)
    fig.tight_layout()
    return fig


def binary_fit_figure(names: Sequence[str], diameters: Sequence[float], dem: pd.DataFrame,
                      models: Mapping[str, pd.DataFrame], phi_points: pd.DataFrame | None = None,
                      phi_curve: pd.DataFrame | None = None):
    """y_com(t) of the binary: DEM symbols, model lines for a few c (the fit thick);
    and bulk phi + beta I against the mixing term, with the composition fit."""
    ncol = 2 if phi_points is not None else 1
    fig, axes = plt.subplots(1, ncol, figsize=(4.6 * ncol, 3.6), squeeze=False)
    ax = axes[0, 0]
    colours = species_colours(list(names), list(diameters))
    for n in names:
        ax.plot(dem["t"], dem[f"y_com_{n}"], "o", ms=3, color=colours[n], label=f"DEM {n}")
    for label, table in models.items():
        fitted = label.startswith("fit")
        for n in names:
            ax.plot(table["t"], table[f"y_com_{n}"], "-" if fitted else ":", color=colours[n], lw=2 if fitted else 1,
                    label=f"model {label}" if n == names[0] else None)
    ax.set_xlabel("t")
    ax.set_ylabel("$y_{com}$")
    ax.legend(fontsize=6.5)
    if phi_points is not None:
        ax2 = axes[0, 1]
        ax2.plot(phi_points["mix"], phi_points["phi_plus_beta_I"], "o", ms=3, alpha=0.6, label="DEM bulk bins")
        if phi_curve is not None:
            ax2.plot(phi_curve["mix"], phi_curve["phi_max"], "k-", label="phi_max(f) fit")
        ax2.set_xlabel("$\\sum f_i f_j (1 - d_j/d_i)$")
        ax2.set_ylabel("$\\phi + \\beta I$")
        ax2.legend(fontsize=6.5)
    fig.tight_layout()
    return fig


def phi_composition_figure(names: Sequence[str], diameters: Sequence[float], dem: tuple[pd.DataFrame, pd.DataFrame],
                           models: Mapping[str, tuple[pd.DataFrame, pd.DataFrame]], t_profile: float):
    """y_com(t) and the phi(y) profile at ``t_profile``: DEM against models (e.g. with and
    without the composition-dependent phi_max)."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.0, 3.6))
    colours = species_colours(list(names), list(diameters))
    dem_ts, dem_prof = dem
    for n in names:
        ax1.plot(dem_ts["t"], dem_ts[f"y_com_{n}"], "o", ms=2.5, color=colours[n], label=f"DEM {n}")
    styles = ["-", "--", ":"]
    for k, (label, (ts, prof)) in enumerate(models.items()):
        for n in names:
            ax1.plot(ts["t"], ts[f"y_com_{n}"], styles[k % 3], color=colours[n], label=label if n == names[0] else None)
        tp = nearest_time(prof, t_profile)
        p = prof[prof["t"] == tp]
        ax2.plot(p["phi"], p["y"], styles[k % 3], color="k", label=f"{label} (t = {tp:g})")
    tp = nearest_time(dem_prof, t_profile)
    p = dem_prof[dem_prof["t"] == tp]
    ax2.plot(p["phi"], p["y"], "o", ms=3, color="0.4", label=f"DEM (t = {tp:g})")
    ax1.set_xlabel("t")
    ax1.set_ylabel("$y_{com}$")
    ax1.legend(fontsize=6)
    ax2.set_xlabel("$\\phi$")
    ax2.set_ylabel("y")
    ax2.legend(fontsize=6)
    fig.tight_layout()
    return fig


#: marker and colour of each source of rheology points
SOURCE_STYLE = {"chute": ("o", "tab:blue", "chutes (one point an angle)"),
                "shear": ("s", "tab:red", "plane shear (one point a cell)"),
                "mixture": ("^", "tab:green", "mixtures, plane shear (not fitted)")}


def joint_rheology_figure(points: pd.DataFrame, fit_mu: Mapping, fit_phi: Mapping,
                          extra: pd.DataFrame | None = None, mu_I_max: float | None = None):
    """mu(I) and phi(I) over every fitted point, chute and shear points distinguished, the joint
    fits, and the residuals (data - fit) below each; log I axis.

    ``points``: ``source, I, I_se, mu, mu_se, phi, phi_se`` (:func:`analysis.calibration.rheology.case_points`,
    drawn with their one-sigma bars);
    ``extra``: points drawn but not fitted (e.g. mixtures, ``source`` = ``mixture``);
    ``mu_I_max``: mu(I) was fitted to I <= this (a dashed line marks it).
    """
    fig, axes = plt.subplots(2, 2, figsize=(9.6, 5.6), sharex="col", gridspec_kw={"height_ratios": [2.2, 1]})
    v, sd = fit_mu["values"], fit_mu["sd"]
    w, sw = fit_phi["values"], fit_phi["sd"]
    shown = pd.concat([points, extra], ignore_index=True) if extra is not None and len(extra) else points
    I_lo = max(1e-4, 0.7 * float(shown["I"].min()))
    I_hi = 1.4 * float(shown["I"].max())
    grid = np.geomspace(I_lo, I_hi, 300)
    curves = (mu_of_I(grid, v["mu_s"], v["mu_m"], v["I0"]), phi_of_I(grid, w["phi_max"], w["beta"]))
    for col, (key, curve) in enumerate(zip(("mu", "phi"), curves)):
        ax, res = axes[0, col], axes[1, col]
        for source, group in shown.groupby("source"):
            marker, colour, label = SOURCE_STYLE.get(source, ("x", "k", source))
            fitted = source != "mixture"
            style = dict(fmt=marker, ms=3.5, color=colour, mfc=colour if fitted else "none", elinewidth=0.8,
                         capsize=1.5, alpha=0.85)
            ax.errorbar(group["I"], group[key], xerr=group["I_se"], yerr=group[f"{key}_se"],
                        label=f"{label}, n = {len(group)}", **style)
            model = (mu_of_I(group["I"], v["mu_s"], v["mu_m"], v["I0"]) if key == "mu"
                     else phi_of_I(group["I"], w["phi_max"], w["beta"]))
            res.errorbar(group["I"], group[key] - model, yerr=group[f"{key}_se"], **style)
        ax.plot(grid, curve, "k-", lw=1.4, label=(
            f"joint fit: $\\mu_s$ = {v['mu_s']:.3f}$\\pm${sd['mu_s']:.3f}, $\\mu_m$ = {v['mu_m']:.3f}$\\pm${sd['mu_m']:.3f},"
            f"\n$I_0$ = {v['I0']:.3f}$\\pm${sd['I0']:.3f} ($\\chi^2_\\nu$ = {fit_mu.get('reduced_chi2', float('nan')):.2g})"
            if key == "mu" else
            f"joint fit: $\\phi_{{max}}$ = {w['phi_max']:.4f}$\\pm${sw['phi_max']:.4f},\n$\\beta$ = {w['beta']:.3f}"
            f"$\\pm${sw['beta']:.3f} ($\\chi^2_\\nu$ = {fit_phi.get('reduced_chi2', float('nan')):.2g})"))
        res.axhline(0.0, color="k", lw=0.8)
        if key == "mu" and mu_I_max is not None:
            for a in (ax, res):
                a.axvline(mu_I_max, color="0.5", ls="--", lw=0.9,
                          label=f"$\\mu(I)$ fitted to I $\\leq$ {mu_I_max:g}" if a is ax else None)
        ax.set_xscale("log")
        ax.set_ylabel("$\\mu = |\\tau|/P$" if key == "mu" else "$\\phi$")
        res.set_ylabel("data - fit")
        res.set_xlabel("I (on the local mean diameter)")
        ax.legend(fontsize=6.5, loc="upper left" if key == "mu" else "lower left")
    axes[0, 0].set_title("$\\mu(I)$: chutes and plane shear", fontsize=9)
    axes[0, 1].set_title("$\\phi(I)$", fontsize=9)
    fig.tight_layout()
    return fig


def mixture_figure(table: pd.DataFrame, fit_mu: Mapping, fit_phi: Mapping):
    """Mixtures' bulk mu and phi (case means) against the monodisperse fit, I on each mean diameter
    (:func:`analysis.calibration.shear.mixture_deviation`): one marker per mixture, one colour per mean."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.0, 3.6))
    v, w = fit_mu["values"], fit_phi["values"]
    if len(table):
        lo, hi = 0.5 * table["I"].min(), 2.0 * table["I"].max()
    else:
        lo, hi = 1e-2, 1.0
    grid = np.geomspace(lo, hi, 200)
    ax1.plot(grid, mu_of_I(grid, v["mu_s"], v["mu_m"], v["I0"]), "k-", label="monodisperse fit")
    ax2.plot(grid, phi_of_I(grid, w["phi_max"], w["beta"]), "k-", label="monodisperse fit")
    colours = {"volume": "tab:green", "harmonic": "tab:purple", "number": "tab:orange"}
    markers = dict(zip(sorted(table["species"].unique()) if len(table) else [], "^vDsp"))
    for (species, mean), g in table.groupby(["species", "mean"]):
        style = dict(color=colours.get(mean, "k"), marker=markers.get(species, "o"), ls="none", ms=5,
                     mfc=colours.get(mean, "k") if mean == "volume" else "none")
        ax1.errorbar(g["I"], g["mu"], yerr=g["dmu_se"], label=f"{species}, I on {mean} mean", **style)
        ax2.errorbar(g["I"], g["phi"], yerr=g["dphi_se"], label=f"{species}, I on {mean} mean", **style)
    for ax, name in ((ax1, "$\\mu$"), (ax2, "$\\phi$")):
        ax.set_xscale("log")
        ax.set_xlabel("I (on the local mean diameter named)")
        ax.set_ylabel(name)
        ax.legend(fontsize=6)
    ax1.set_title("mixtures in plane shear vs the monodisperse $\\mu(I)$", fontsize=9)
    fig.tight_layout()
    return fig
