"""Summary table of DEM-vs-model errors over all DEM cases."""

import sys
from pathlib import Path

from analysis.compare import write_summary

sys.stderr = open(snakemake.log[0], "w")

write_summary([Path(p).parent for p in snakemake.input], Path(snakemake.output.table).parent)
