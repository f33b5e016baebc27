#!/bin/bash
# Installs what bondgran needs on Debian 12 (only the packages that are missing), fetches the
# LAMMPS headers Debian does not ship, and builds build/lmp_bondgran and build/libbondgran.so.
# Safe to re-run; as a non-root user it needs the packages to be installed already.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(lammps liblammps-dev python3-lammps openmpi-bin libopenmpi-dev python3-mpi4py
          python3-numpy python3-scipy python3-matplotlib python3-mdanalysis python3-pytest
          cmake make g++ xz-utils)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing Debian packages: ${missing[*]} (run as root to install them)" >&2
    exit 1
  fi
  echo "setup.sh: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" > /dev/null
fi

scripts/fetch_lammps_headers.sh .cache/lammps-headers
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" > /dev/null
echo "setup.sh: built build/lmp_bondgran and build/libbondgran.so"
