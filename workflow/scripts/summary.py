"""Summary table of DEM-vs-model errors over all DEM cases."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")

from analysis.compare import write_summary  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

write_summary([Path(p).parent for p in snakemake.input], Path(snakemake.output.table).parent)
