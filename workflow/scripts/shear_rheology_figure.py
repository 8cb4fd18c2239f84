"""The joint fit's figure: chute and shear case points (mixtures drawn, not fitted), residuals below."""

import sys
from pathlib import Path

import pandas as pd

from analysis.calibration import rheology as cal
from analysis.calibration.bulk import read_bulk
from analysis.calibration.figures import joint_rheology_figure
from analysis.figures import save

sys.stderr = open(snakemake.log[0], "w")

fit = snakemake.params.fit
# the fitted points as the fit took them (rheology.json); the mixtures, not fitted, from their bulk files
points = pd.DataFrame(fit["points"], columns=list(cal.POINT_COLUMNS))
mixtures = [read_bulk(Path(p).parent) for p in snakemake.input.mixtures]
extra = cal.case_points(mixtures, "mixture")
pd.concat([points, extra], ignore_index=True).to_csv(snakemake.output.points, index=False)
out = snakemake.output.figure
save(joint_rheology_figure(points, fit["mu_of_I"], fit["phi_of_I"], extra, fit.get("mu_I_max")), out[:-4],
     snakemake.config["figure_formats"])
print({k: fit[k]["values"] for k in ("mu_of_I", "phi_of_I")}, file=sys.stderr)
