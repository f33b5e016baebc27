#!/bin/bash
# Installs what bondgran needs on Debian 12 (only the packages that are missing), fetches the
# LAMMPS headers Debian does not ship, and builds build/lmp_bondgran and build/libbondgran.so.
# Safe to re-run; as a non-root user it needs the packages to be installed already.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(lammps liblammps-dev python3-lammps openmpi-bin libopenmpi-dev python3-mpi4py
          python3-numpy python3-scipy python3-matplotlib python3-mdanalysis python3-pytest
          python3-venv python3-setuptools
          cmake make g++ xz-utils)
# installed without their recommended packages: python3-meshio's (VTK output) bring
# python3-netcdf4, whose import by MDAnalysis prints a numpy binary-size RuntimeWarning
bare_packages=(python3-meshio)
missing=() missing_bare=()
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
for p in "${bare_packages[@]}"; do installed "$p" || missing_bare+=("$p"); done
all_missing=("${missing[@]}" "${missing_bare[@]}")
if [ ${#all_missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing Debian packages: ${all_missing[*]} (run as root to install them)" >&2
    exit 1
  fi
  echo "setup.sh: installing ${all_missing[*]}"
  apt-get update -qq
  if [ ${#missing[@]} -gt 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" > /dev/null
  fi
  if [ ${#missing_bare[@]} -gt 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      "${missing_bare[@]}" > /dev/null
  fi
fi

scripts/fetch_lammps_headers.sh .cache/lammps-headers
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" > /dev/null
echo "setup.sh: built build/lmp_bondgran and build/libbondgran.so"
