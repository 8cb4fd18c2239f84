#!/usr/bin/env bash
# The test job (what CI runs): install what is missing, then the unit and integration tests
# (LAMMPS for real), the workflow lint and dry runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MPLBACKEND=Agg
python3 -m pytest -q -rs "$@"
