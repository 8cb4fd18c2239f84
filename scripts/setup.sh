#!/usr/bin/env bash
# Installs everything the workbench needs on a stock Debian 12 (idempotent): Debian's LAMMPS
# with Open MPI, Chromium (the report check), python3-venv where missing, and this package with
# its Python dependencies in the project's own virtual environment .venv (Debian's python3 is
# externally managed, PEP 668). Run as root or with sudo available.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${SEGBENCH_PYTHON:-python3}

need_apt=()
command -v lmp >/dev/null 2>&1 || need_apt+=(lammps)
command -v mpirun >/dev/null 2>&1 || need_apt+=(openmpi-bin)
if [ "${SEGBENCH_WITH_CHROMIUM:-1}" = 1 ]; then
  command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
  command -v chromedriver >/dev/null 2>&1 || need_apt+=(chromium-driver)
fi
[ -x .venv/bin/python ] || "$PYTHON" -c 'import ensurepip, venv' >/dev/null 2>&1 || need_apt+=(python3-venv)
if [ ${#need_apt[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${need_apt[@]}"
fi

[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/python -m pip install -q --disable-pip-version-check -e ".[dev,cluster]"
lmp -h | sed -n '/^Large-scale/,/^$/p' | head -3 || true
