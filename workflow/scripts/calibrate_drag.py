"""c from the binary calibration mixture(s), chi_phi from their bulk phi; write the fitted set
(analysis.calibration.drag, with the model run by continuum.run)."""

import json
import sys
from pathlib import Path

import pandas as pd

from analysis.calibration.bulk import read_bulk
from analysis.calibration.drag import Mixture, fit_drag
from analysis.figures import save
from continuum import ModelError, run
from scene import load_scene
from scene.parameter_sets import write_parameter_set

sys.stderr = open(snakemake.log[0], "w")

inp, out = snakemake.input, snakemake.output
mixtures = [Mixture(load_scene(scene_path), pd.read_csv(ts_path), *read_bulk(Path(bulk_path).parent))
            for scene_path, ts_path, bulk_path in zip(inp.scenes, inp.dem_timeseries, inp.bulk)]
result = fit_drag(mixtures, json.loads(Path(inp.rheology).read_text()), snakemake.params.settings, inp.bulk,
                  solve=lambda scene, h_min: run(scene, h_min=h_min), model_errors=(ModelError,))
write_parameter_set(out.parameters, result.parameter_set, header="Model parameters fitted from this run's own DEM "
                        "(workflow/rules/calibration.smk). One-sigma uncertainties and residuals under 'fit'.")
Path(out.drag).write_text(json.dumps(result.facts, indent=1))
save(result.figure, out.figure[:-4], snakemake.config["figure_formats"])
print(f"c = {result.drag.values['c']:.4g} +- {result.drag.sd['c']:.2g}; "
      f"chi_phi = {result.chi.values['chi_phi']:.4g} +- {result.chi.sd['chi_phi']:.2g}", file=sys.stderr)
