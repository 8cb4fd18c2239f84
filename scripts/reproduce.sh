#!/usr/bin/env bash
# The main job: install what is missing, then run the whole workflow on the default
# (small-scale) scene set.  Extra arguments go to snakemake, e.g. `continuum` or `--dry-run`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export PATH="$PWD/.venv/bin:$PATH"
snakemake --cores "${CORES:-all}" "$@"
# the whole run (no arguments): also the HTML report of every figure
if [ "$#" -eq 0 ]; then
    snakemake --report results/report.html
fi
