"""c from the binary calibration mixture(s), chi_phi from their bulk phi; write the fitted set.

The model (paper's formulation, one phi_max) with the rheology just fitted is run for trial
values of c, each holding the DEM layer's material (h_min = solid depth / phi_max), and c
minimises the misfit of y_com_i(t) - y_com_i(0) over species and DEM frames (bounded Brent).
"""

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.calibration import rheology as cal
from analysis.calibration import figures as cf
from analysis.figures import save
from continuum import ModelError, run
from continuum.closures import phi_max_of_composition
from scene import PARAMETER_NAMES, load_scene
from scene.parameter_sets import PAPER_PARAMETERS, write_parameter_set
from scene.solids import depth_at_rest

sys.stderr = open(snakemake.log[0], "w")

inp, out, cfg = snakemake.input, snakemake.output, snakemake.params.settings
rheology = json.loads(Path(inp.rheology).read_text())
fitted = {**rheology["mu_of_I"]["values"], **rheology["phi_of_I"]["values"], **rheology["pressure_ratio"]["values"]}
mixtures = []
for scene_path, ts_path, bulk_path in zip(inp.scenes, inp.dem_timeseries, inp.bulk):
    sc = load_scene(scene_path)
    dem = pd.read_csv(ts_path)
    summary, prof = cal.read_bulk(Path(bulk_path).parent)
    mixtures.append((sc, dem, summary, prof))
if not mixtures:
    raise SystemExit("no calibration mixture: c cannot be fitted (add one to config/calibration)")
base = dict(mixtures[0][0].params)

def model_run(sc, dem, c):
    """The model of a mixture with the fitted rheology and drag c, holding the DEM's material."""
    trial = sc.with_changes(model={**sc.model, **fitted, "c": float(c)})
    return run(trial, h_min=depth_at_rest(float(dem["solid_depth"].iloc[0]), fitted["phi_max"]))

def sse(c):
    total = 0.0
    for sc, dem, _, _ in mixtures:
        names = sc.species_names
        try:
            ts = model_run(sc, dem, c).timeseries()
        except ModelError as exc:
            print(f"c = {c:.4g}: {exc}", file=sys.stderr)
            return float("inf")
        total += cal.ycom_sse(dem["t"].to_numpy(), dem[[f"y_com_{n}" for n in names]].to_numpy().T,
                              ts["t"].to_numpy(), ts[[f"y_com_{n}" for n in names]].to_numpy().T)[0]
    print(f"c = {c:.5g}: sse {total:.6g}", file=sys.stderr, flush=True)
    return total

n_points = sum(len(dem) * len(sc.species) for sc, dem, _, _ in mixtures)
drag = cal.fit_scalar(sse, tuple(cfg["drag_bounds"]), n_points, "c", xtol=1e-2)
c_fit = drag.values["c"]

# composition-dependent phi_max from the mixtures' bulk bins
f_all, I_all, phi_all, mix_all = [], [], [], []
for sc, _, summary, prof in mixtures:
    b = prof[prof["bulk"].astype(bool)]
    f = np.vstack([b[f"phi_{n}"] / b["phi"] for n in sc.species_names])
    f_all.append(f)
    I_all.append(b["I"].to_numpy())
    phi_all.append(b["phi"].to_numpy())
    mix_all.append(phi_max_of_composition(f, sc.diameters, 0.0, 1.0))
diameters = mixtures[0][0].diameters
chi = cal.fit_phi_composition(np.concatenate(phi_all), np.concatenate(I_all), np.hstack(f_all), diameters,
                              fitted["phi_max"], fitted["beta"])

values = {**{k: base[k] for k in PARAMETER_NAMES}, **fitted, "c": c_fit, "chi_phi": chi.values["chi_phi"]}
steady = rheology["angles_used"]
provenance = (
    f"fitted from this workbench's DEM (same contact model): mu(I), phi(I) and a from steady monodisperse chutes "
    f"at {', '.join(f'{t:g}' for t in steady)} deg (rejected: "
    f"{', '.join(f'{k} deg {v}' for k, v in rheology['angles_rejected'].items()) or 'none'}); c from the y_com(t) "
    f"of {', '.join(sc.name for sc, *_ in mixtures)}; chi_phi (composition-dependent phi_max, used only with "
    f"model.phi_composition) from their bulk phi; b and the Yennemadi constants as given by the paper"
    + (f"; mu(I) and phi(I) fitted to the chutes together with plane-shear cells at imposed pressure "
       f"({', '.join(rheology['shear']['cases_used'])}; I {rheology['I_range'][0]:.2g}-{rheology['I_range'][1]:.2g})"
       if rheology.get("shear") else ""))
fit_block = {
    "scenes": sorted({str(Path(p)) for p in [*rheology["cases"], *(Path(b).parent for b in inp.bulk)]}),
    "seeds": {**{a["case"]: a["seeds"] for a in rheology["per_angle"]},
              **{f"{sc.name}.{sc.variant}": list(sc.dem["seeds"]) for sc, *_ in mixtures}},
    "variant": mixtures[0][0].variant,
    "angles_used": steady, "angles_rejected": rheology["angles_rejected"],
    "mu_of_I": rheology["mu_of_I"], "weakly_determined": rheology.get("weakly_determined", {}),
    "I_range": rheology.get("I_range"), "phi_of_I": rheology["phi_of_I"], "pressure_ratio": rheology["pressure_ratio"],
    "drag": {**drag.as_dict(), "misfit": "sum over species and DEM frames of (y_com(t) - y_com(0)) model - DEM",
             "bounds": list(cfg["drag_bounds"])},
    "phi_composition": chi.as_dict(),
    "per_angle": rheology["per_angle"],
    **({k: rheology[k] for k in ("sources", "chutes_only", "shear_only", "shear", "residuals_by_I")}
       if rheology.get("shear") else {}),
    "settings": dict(cfg),
    "not_fitted": {k: base[k] for k in PAPER_PARAMETERS},
}
pset = cal.parameter_set("refit", values, base, provenance, fit_block)
write_parameter_set(out.parameters, pset, header="Model parameters fitted from this run's own DEM "
                        "(workflow/rules/calibration.smk). One-sigma uncertainties and residuals under 'fit'.")
Path(out.drag).write_text(json.dumps({"drag": drag.as_dict(), "phi_composition": chi.as_dict(),
                                      "values": values, "angles_used": steady,
                                      "angles_rejected": rheology["angles_rejected"]}, indent=1))

sc, dem, summary, prof = mixtures[0]
models = {f"fit c = {c_fit:.3g}": model_run(sc, dem, c_fit).timeseries()}
for factor in (0.5, 2.0):
    try:
        models[f"c = {factor * c_fit:.3g}"] = model_run(sc, dem, factor * c_fit).timeseries()
    except ModelError:
        pass
mix = np.concatenate(mix_all)
points = pd.DataFrame({"mix": mix, "phi_plus_beta_I": np.concatenate(phi_all) + fitted["beta"] * np.concatenate(I_all)})
grid = np.linspace(0, max(mix.max(), 0.01) * 1.1, 20)
curve = pd.DataFrame({"mix": grid, "phi_max": fitted["phi_max"] + chi.values["chi_phi"] * grid})
save(cf.binary_fit_figure(sc.species_names, sc.diameters, dem, models, points, curve), out.figure[:-4], snakemake.config["figure_formats"])
print(f"c = {c_fit:.4g} +- {drag.sd['c']:.2g}; chi_phi = {chi.values['chi_phi']:.4g} +- {chi.sd['chi_phi']:.2g}",
      file=sys.stderr)
