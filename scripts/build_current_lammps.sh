#!/bin/bash
# The bondgran styles for a current LAMMPS: builds LAMMPS 4 Feb 2025 (Debian 13's source package,
# lammps_20250204+dfsg.1) with the packages the project and its comparisons need (MOLECULE,
# GRANULAR, BPM, PLUGIN; this machine's OpenMPI), cached in .cache/lammps-current/ (its lmp in
# .cache/lammps-current/build/lmp), then the styles as a plugin against it:
# build-current/libbondgran_plugin.so. The Debian 12 build (build/, scripts/setup.sh) stays the
# default and is not touched.
#
#   bash scripts/build_current_lammps.sh
#   LAMMPS_PLUGIN_PATH=build-current .cache/lammps-current/build/lmp -in inputs/ucs.in -var data X
#
# Needs cmake, a C++17 compiler, OpenMPI and network access once (132 MB); about 3 min on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cache=$root/.cache/lammps-current
version=20250204+dfsg.1
tree=$cache/lammps-4Feb2025
url=${BONDGRAN_LAMMPS_URL:-http://deb.debian.org/debian/pool/main/l/lammps/lammps_${version}.orig.tar.xz}
jobs=$(nproc 2>/dev/null || echo 2)
mkdir -p "$cache"
if [ ! -f "$tree/src/lammps.h" ]; then
  tarball=$cache/lammps_${version}.orig.tar.xz
  if [ ! -f "$tarball" ]; then
    curl -fsSL -o "$tarball.part" "$url"
    mv "$tarball.part" "$tarball"
  fi
  tar -xf "$tarball" -C "$cache"
fi
if [ ! -x "$cache/build/lmp" ]; then
  cmake -S "$tree/cmake" -B "$cache/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=on \
    -DBUILD_OMP=off -DBUILD_SHARED_LIBS=on -DPKG_MOLECULE=on -DPKG_GRANULAR=on -DPKG_BPM=on \
    -DPKG_PLUGIN=on > "$cache/configure.log"
  cmake --build "$cache/build" -j"$jobs" > "$cache/build.log"
fi
cmake -S "$root" -B "$root/build-current" -DBONDGRAN_LAMMPS_SOURCE="$tree" \
  -DBONDGRAN_LAMMPS_BUILD="$cache/build" > "$cache/plugin-configure.log"
cmake --build "$root/build-current" --target bondgran_plugin -j"$jobs" > "$cache/plugin-build.log"
echo "build_current_lammps: $("$cache/build/lmp" -h | sed -n 's/^Large-scale.*- \(.*\)$/\1/p;/^LAMMPS version/p' | head -1)"
echo "build_current_lammps: lmp in $cache/build/lmp, the plugin in $root/build-current/libbondgran_plugin.so"
