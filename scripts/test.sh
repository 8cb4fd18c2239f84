#!/usr/bin/env bash
# The test job (what CI runs): install what is missing, start a one-node SLURM cluster for the
# cluster-path tests (tests/test_slurm.py), then the unit and integration tests (LAMMPS and
# SLURM for real), the workflow lint and dry runs. The SLURM daemons this run started are
# stopped at the end; a cluster that was already up stays up.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
started=$(mktemp)
trap '$SUDO bash scripts/slurm_stop.sh "$started"' EXIT
$SUDO bash scripts/slurm_start.sh --record "$started"
export MPLBACKEND=Agg
export PATH="$PWD/.venv/bin:$PATH"
.venv/bin/python -m pytest -q -rs "$@"
