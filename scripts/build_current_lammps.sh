#!/bin/bash
# The bondgran styles for a current LAMMPS: builds LAMMPS from Debian's source package with the
# packages the project and its comparisons need (MOLECULE, GRANULAR, BPM, PLUGIN; this machine's
# OpenMPI), cached in .cache/lammps-VERSION/ (its lmp in .cache/lammps-VERSION/build/lmp), then
# the styles as a plugin against it: build-VERSION/libbondgran_plugin.so. The Debian 12 build
# (build/, scripts/setup.sh) stays the default and is not touched.
#
#   bash scripts/build_current_lammps.sh [VERSION]
#     20250204   LAMMPS 4 Feb 2025, Debian 13's (default)
#     20260704   LAMMPS 4 Jul 2026, Debian sid's
#   LAMMPS_PLUGIN_PATH=build-20250204 .cache/lammps-20250204/build/lmp -in inputs/ucs.in -var data X
#
# Needs cmake, a C++17 compiler, OpenMPI and network access once (130-210 MB); about 3 min on 2
# cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
version=${1:-20250204}
case "$version" in
  20250204) archive=lammps_20250204+dfsg.1.orig.tar.xz; top=lammps-4Feb2025/ ;;
  20260704) archive=lammps_20260704+dfsg.orig.tar.gz; top= ;;
  *) echo "build_current_lammps: version $version: 20250204 or 20260704" >&2; exit 1 ;;
esac
cache=$root/.cache/lammps-$version
tree=$cache/source
url=${BONDGRAN_LAMMPS_URL:-http://deb.debian.org/debian/pool/main/l/lammps/$archive}
jobs=$(nproc 2>/dev/null || echo 2)
mkdir -p "$cache"
if [ ! -f "$tree/src/lammps.h" ]; then
  if [ ! -f "$cache/$archive" ]; then
    curl -fsSL -o "$cache/$archive.part" "$url"
    mv "$cache/$archive.part" "$cache/$archive"
  fi
  mkdir -p "$tree"
  tar -xf "$cache/$archive" -C "$tree" ${top:+--strip-components=1}
fi
if [ ! -x "$cache/build/lmp" ]; then
  cmake -S "$tree/cmake" -B "$cache/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=on \
    -DBUILD_OMP=off -DBUILD_SHARED_LIBS=on -DPKG_MOLECULE=on -DPKG_GRANULAR=on -DPKG_BPM=on \
    -DPKG_PLUGIN=on > "$cache/configure.log"
  cmake --build "$cache/build" -j"$jobs" > "$cache/build.log"
fi
cmake -S "$root" -B "$root/build-$version" -DBONDGRAN_LAMMPS_SOURCE="$tree" \
  -DBONDGRAN_LAMMPS_BUILD="$cache/build" > "$cache/plugin-configure.log"
cmake --build "$root/build-$version" --target bondgran_plugin -j"$jobs" \
  > "$cache/plugin-build.log"
echo "build_current_lammps: LAMMPS $("$cache/build/lmp" -h | sed -n 's/^Large-scale.* - //p')"
echo "build_current_lammps: lmp in $cache/build/lmp, the plugin in" \
  "$root/build-$version/libbondgran_plugin.so"
