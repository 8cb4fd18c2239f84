#!/usr/bin/env bash
# Installs everything the workbench needs on a fresh Debian machine (idempotent):
# Debian's LAMMPS with Open MPI, Chromium (report check), and this package with its Python
# dependencies.  Run as root (or with sudo available).
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
command -v lmp >/dev/null 2>&1 || need_apt+=(lammps)
command -v mpirun >/dev/null 2>&1 || need_apt+=(openmpi-bin)
if [ "${SEGBENCH_WITH_CHROMIUM:-1}" = 1 ]; then
  command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
  command -v chromedriver >/dev/null 2>&1 || need_apt+=(chromium-driver)
fi
if [ ${#need_apt[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${need_apt[@]}"
fi

python3 -m pip install -q --disable-pip-version-check -e ".[dev,cluster]"
lmp -h | sed -n '/^Large-scale/,/^$/p' | head -3 || true
