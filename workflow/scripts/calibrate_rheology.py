"""Fit mu(I), phi(I) and a from the monodisperse calibration cases (with the plane-shear cells,
when there are any, fitted together with the chutes); figures with the fits.

Too few steady angles: no fit is written (the reason goes to results/calibration/FAILED.txt
and the log), and the job fails, so no comparison runs on an unfitted set.
"""

import sys
from pathlib import Path

from analysis.calibration import rheology as cal
from analysis.calibration.bulk import CalibrationError, read_bulk
from analysis.calibration.settings import Settings
from analysis.calibration import figures as cf
from analysis.figures import save

sys.stderr = open(snakemake.log[0], "w")

dirs = [Path(p).parent for p in snakemake.input.bulk]
out = snakemake.output
shear_settings = snakemake.params.settings["shear"]
# with the cells, the chutes give a and a check of the cells' curve: they need fewer angles
min_steady = (shear_settings["min_steady_angles"] if snakemake.input.shear
              else Settings.from_config(snakemake.params.settings).min_steady_angles)
try:
    fit = cal.rheology_from_files(dirs, min_steady, out.fit,
                                  Path(out.fit).parent / "FAILED.txt",
                                  shear_dirs=[Path(p).parent for p in snakemake.input.shear],
                                  mu_I_max=shear_settings["mu_I_max"])
except CalibrationError as exc:
    print(f"calibration failed: {exc}", file=sys.stderr)
    raise SystemExit(1)
cases = [read_bulk(d) for d in dirs]
save(cf.mu_I_figure(cases, fit["mu_of_I"]), out.mu[:-4], snakemake.config["figure_formats"])
save(cf.phi_I_figure(cases, fit["phi_of_I"], fit["pressure_ratio"]), out.phi[:-4], snakemake.config["figure_formats"])
print({k: fit[k]["values"] for k in ("mu_of_I", "phi_of_I", "pressure_ratio")}, file=sys.stderr)
print(f"angles used {fit['angles_used']}, rejected {fit['angles_rejected']}", file=sys.stderr)
