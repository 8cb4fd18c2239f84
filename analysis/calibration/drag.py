"""The drag coefficient ``c`` from the calibration mixture(s), ``chi_phi`` from their bulk phi,
and the parameter set the whole calibration gives.

The model (paper's formulation, one phi_max) with the rheology just fitted is run for trial
values of c, each holding the DEM layer's material (h_min = solid depth / phi_max), and c
minimises the misfit of y_com_i(t) - y_com_i(0) over species and DEM frames (bounded Brent).

The analysis may use only the model's closures, so the model run comes in as a function
(``solve(scene, h_min)``: the workflow passes ``continuum.run``).
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from continuum.closures import phi_max_of_composition
from scene import PARAMETER_NAMES, Scene
from scene.parameter_sets import PAPER_PARAMETERS
from scene.solids import depth_at_rest

from . import figures as cf
from . import rheology as cal


@dataclasses.dataclass
class Mixture:
    """One calibration mixture: its scene, DEM time series and bulk state (:func:`rheology.read_bulk`)."""

    scene: Scene
    dem: pd.DataFrame
    summary: Mapping[str, Any]
    profiles: pd.DataFrame


@dataclasses.dataclass
class DragFit:
    """What :func:`fit_drag` gives: the fits, the parameter values and set, the facts of
    ``drag.json`` and the figure of the fit."""

    drag: cal.Fit
    chi: cal.Fit
    values: dict
    parameter_set: dict
    facts: dict
    figure: Any


def _provenance(rheology: Mapping, mixtures: Sequence[Mixture]) -> str:
    steady = rheology["angles_used"]
    return (
        f"fitted from this workbench's DEM (same contact model): mu(I), phi(I) and a from steady monodisperse chutes "
        f"at {', '.join(f'{t:g}' for t in steady)} deg (rejected: "
        f"{', '.join(f'{k} deg {v}' for k, v in rheology['angles_rejected'].items()) or 'none'}); c from the y_com(t) "
        f"of {', '.join(m.scene.name for m in mixtures)}; chi_phi (composition-dependent phi_max, used only with "
        f"model.phi_composition) from their bulk phi; b and the Yennemadi constants as given by the paper"
        + (f"; mu(I) and phi(I) fitted to the chutes together with plane-shear cells at imposed pressure "
           f"({', '.join(rheology['shear']['cases_used'])}; I {rheology['I_range'][0]:.2g}-{rheology['I_range'][1]:.2g})"
           if rheology.get("shear") else ""))


def fit_drag(mixtures: Sequence[Mixture], rheology: Mapping, settings: Mapping, bulk_files: Sequence[str | Path],
             solve: Callable[[Scene, float], Any], model_errors: tuple[type[BaseException], ...] = ()) -> DragFit:
    """Fit ``c`` and ``chi_phi`` (module doc) and assemble the refitted parameter set.

    Parameters
    ----------
    mixtures : sequence of Mixture
        The calibration mixtures (at least one).
    rheology : mapping
        The rheology fit (``rheology.json`` of :func:`rheology.rheology_from_files`).
    settings : mapping
        The config's ``calibration`` section (``drag_bounds``).
    bulk_files : sequence of path
        The mixtures' ``bulk.json`` (their folders are named in the set's ``fit.scenes``).
    solve : callable
        ``solve(scene, h_min)`` -> the model's result (with ``.timeseries()``).
    model_errors : tuple of exception types
        What ``solve`` raises for a trial c the model cannot run (its misfit is infinite).
    """
    if not mixtures:
        raise SystemExit("no calibration mixture: c cannot be fitted (add one to config/calibration)")
    fitted = {**rheology["mu_of_I"]["values"], **rheology["phi_of_I"]["values"], **rheology["pressure_ratio"]["values"]}
    base = dict(mixtures[0].scene.params)

    def model_run(sc, dem, c):
        """The model of a mixture with the fitted rheology and drag c, holding the DEM's material."""
        trial = sc.with_changes(model={**sc.model, **fitted, "c": float(c)})
        return solve(trial, depth_at_rest(float(dem["solid_depth"].iloc[0]), fitted["phi_max"]))

    def sse(c):
        total = 0.0
        for m in mixtures:
            names = m.scene.species_names
            try:
                ts = model_run(m.scene, m.dem, c).timeseries()
            except model_errors as exc:
                print(f"c = {c:.4g}: {exc}", file=sys.stderr)
                return float("inf")
            total += cal.ycom_sse(m.dem["t"].to_numpy(), m.dem[[f"y_com_{n}" for n in names]].to_numpy().T,
                                  ts["t"].to_numpy(), ts[[f"y_com_{n}" for n in names]].to_numpy().T)[0]
        print(f"c = {c:.5g}: sse {total:.6g}", file=sys.stderr, flush=True)
        return total

    n_points = sum(len(m.dem) * len(m.scene.species) for m in mixtures)
    drag = cal.fit_scalar(sse, tuple(settings["drag_bounds"]), n_points, "c", xtol=1e-2)
    c_fit = drag.values["c"]

    # composition-dependent phi_max from the mixtures' bulk bins
    f_all, I_all, phi_all, mix_all = [], [], [], []
    for m in mixtures:
        b = m.profiles[m.profiles["bulk"].astype(bool)]
        f = np.vstack([b[f"phi_{n}"] / b["phi"] for n in m.scene.species_names])
        f_all.append(f)
        I_all.append(b["I"].to_numpy())
        phi_all.append(b["phi"].to_numpy())
        mix_all.append(phi_max_of_composition(f, m.scene.diameters, 0.0, 1.0))
    diameters = mixtures[0].scene.diameters
    chi = cal.fit_phi_composition(np.concatenate(phi_all), np.concatenate(I_all), np.hstack(f_all), diameters,
                                  fitted["phi_max"], fitted["beta"])

    values = {**{k: base[k] for k in PARAMETER_NAMES}, **fitted, "c": c_fit, "chi_phi": chi.values["chi_phi"]}
    steady = rheology["angles_used"]
    fit_block = {
        "scenes": sorted({str(Path(p)) for p in [*rheology["cases"], *(Path(b).parent for b in bulk_files)]}),
        "seeds": {**{a["case"]: a["seeds"] for a in rheology["per_angle"]},
                  **{f"{m.scene.name}.{m.scene.variant}": list(m.scene.dem["seeds"]) for m in mixtures}},
        "variant": mixtures[0].scene.variant,
        "angles_used": steady, "angles_rejected": rheology["angles_rejected"],
        "mu_of_I": rheology["mu_of_I"], "weakly_determined": rheology.get("weakly_determined", {}),
        "I_range": rheology.get("I_range"), "phi_of_I": rheology["phi_of_I"],
        "pressure_ratio": rheology["pressure_ratio"],
        "drag": {**drag.as_dict(), "misfit": "sum over species and DEM frames of (y_com(t) - y_com(0)) model - DEM",
                 "bounds": list(settings["drag_bounds"])},
        "phi_composition": chi.as_dict(),
        "per_angle": rheology["per_angle"],
        **({k: rheology[k] for k in ("sources", "chutes_only", "shear_only", "shear", "residuals_by_I")}
           if rheology.get("shear") else {}),
        "settings": dict(settings),
        "not_fitted": {k: base[k] for k in PAPER_PARAMETERS},
    }
    pset = cal.parameter_set("refit", values, base, _provenance(rheology, mixtures), fit_block)
    facts = {"drag": drag.as_dict(), "phi_composition": chi.as_dict(), "values": values, "angles_used": steady,
             "angles_rejected": rheology["angles_rejected"]}

    # the figure: the first mixture with the fitted c and half and twice it
    first = mixtures[0]
    sc, dem = first.scene, first.dem
    models = {f"fit c = {c_fit:.3g}": model_run(sc, dem, c_fit).timeseries()}
    for factor in (0.5, 2.0):
        try:
            models[f"c = {factor * c_fit:.3g}"] = model_run(sc, dem, factor * c_fit).timeseries()
        except model_errors:
            pass
    mix = np.concatenate(mix_all)
    points = pd.DataFrame({"mix": mix,
                           "phi_plus_beta_I": np.concatenate(phi_all) + fitted["beta"] * np.concatenate(I_all)})
    grid = np.linspace(0, max(mix.max(), 0.01) * 1.1, 20)
    curve = pd.DataFrame({"mix": grid, "phi_max": fitted["phi_max"] + chi.values["chi_phi"] * grid})
    figure = cf.binary_fit_figure(sc.species_names, sc.diameters, dem, models, points, curve)
    return DragFit(drag=drag, chi=chi, values=values, parameter_set=pset, facts=facts, figure=figure)
