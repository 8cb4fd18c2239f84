"""Summary table of DEM-vs-model errors over all DEM cases."""

import gc

gc.disable()  # no collections while the modules load: scene.cli.freeze_imports() turns them on again

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.stderr = open(snakemake.log[0], "w")

from analysis.compare import write_summary  # noqa: E402
from scene.cli import freeze_imports  # noqa: E402

freeze_imports()

write_summary([Path(p).parent for p in snakemake.input], Path(snakemake.output.table).parent)
