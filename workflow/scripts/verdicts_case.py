"""Verdicts of one DEM case per observable, and its band figure (analysis.verdicts)."""

import json
import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from analysis import figures as fg  # noqa: E402
from analysis import verdicts as vd  # noqa: E402
from analysis.verdict_report import band_figure  # noqa: E402
from scene import load_scene  # noqa: E402

inp, out = snakemake.input, snakemake.output
sc = load_scene(inp.scene)
model_ts, band, dem_ts = (pd.read_csv(p) for p in (inp.model_timeseries, inp.band, inp.dem_timeseries))
inside = (dem_ts["t"] >= model_ts["t"].min() - 1e-9) & (dem_ts["t"] <= model_ts["t"].max() + 1e-9)
dem_ts = dem_ts[inside].reset_index(drop=True)
at_dem = {"t": dem_ts["t"].to_numpy()}
band_at = {"t": dem_ts["t"].to_numpy()}
for col in model_ts.columns.drop("t"):
    at_dem[col] = np.interp(dem_ts["t"], model_ts["t"], model_ts[col])
    if col in band:
        band_at[col] = np.interp(dem_ts["t"], band["t"], band[col])
systematic = {}
if "scale" in inp.keys():
    scale = pd.read_csv(inp.scale)
    box = scale[scale["label"].str.startswith("larger box")]
    if len(box):
        row = box.iloc[0]
        for s in sc.species_names:
            if f"ycom_rms_{s}" in row and np.isfinite(row[f"ycom_rms_{s}"]):
                systematic[f"y_com_{s}"] = float(row[f"ycom_rms_{s}"])
        for col in ("v_avg", "phi_avg", "h"):
            if f"{col}_rel" in row and np.isfinite(row[f"{col}_rel"]):
                # relative RMS of the box difference times this case's own DEM level
                systematic[col] = float(row[f"{col}_rel"]) * float(np.sqrt(np.mean(dem_ts[col] ** 2)))
table = vd.case_verdicts(snakemake.wildcards.case, pd.DataFrame(at_dem), dem_ts, pd.DataFrame(band_at), systematic,
                         threshold=snakemake.params.threshold)
band_note = json.loads(open(inp.band_facts).read())["note"]
if band_note:
    table["note"] = [f"{n}; calibration band: {band_note}" if n else f"calibration band: {band_note}" for n in table["note"]]
table.to_csv(out.table, index=False, float_format="%.6g")
fig = band_figure(sc.species_names, sc.diameters, dem_ts, model_ts, band, title=snakemake.wildcards.case)
fg.save(fig, out.figure[:-4], ["png"])
print(table[["observable", "difference_rms", "sigma", "z", "verdict"]].to_string(), file=sys.stderr)
