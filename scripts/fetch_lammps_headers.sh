#!/bin/bash
# Fetch the C++ headers of Debian's LAMMPS (29 Sep 2021 Update 2) from the matching Debian
# *source* package. liblammps-dev ships only 34 headers and no {fmt}; building styles needs all
# of src/*.h, the package folders' headers and src/fmt (LAMMPS's bundled fmt v7, fmt::v7_lmp).
#
# Usage: scripts/fetch_lammps_headers.sh DEST      (DEST/src/atom.h exists afterwards)
# Needs apt access. As root it adds a deb-src entry for bookworm if none is configured.
set -euo pipefail
dest=${1:?usage: $0 DEST}
if [ -f "$dest/src/atom.h" ] && [ -f "$dest/src/fmt/format.h" ]; then
  exit 0
fi
version=$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null || true)
if [ -z "$version" ]; then
  echo "fetch_lammps_headers: liblammps-dev is not installed (run scripts/setup.sh)" >&2
  exit 1
fi
srclist=/etc/apt/sources.list.d/lammps-src.sources
if ! grep -rqs '^Types:.*deb-src\|^deb-src' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "fetch_lammps_headers: no deb-src entry in apt sources; run as root or add one" >&2
    exit 1
  fi
  uris=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  cat > "$srclist" <<SRC
Types: deb-src
URIs: ${uris:-http://deb.debian.org/debian}
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  apt-get update -qq
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
( cd "$tmp" && apt-get source --download-only -qq "lammps=$version" 2>&1 | grep -v '^W: Download is performed unsandboxed' || true )
tarball=$(ls "$tmp"/lammps_*.orig.tar.* 2>/dev/null | head -1)
if [ -z "$tarball" ]; then
  echo "fetch_lammps_headers: apt-get source lammps=$version did not produce an orig tarball" >&2
  exit 1
fi
mkdir -p "$dest"
# '*' matches '/' in GNU tar patterns, so '*/src/*.h' also takes src/MOLECULE/*.h etc.
tar -xf "$tarball" -C "$dest" --strip-components=1 --wildcards '*/src/*.h' '*/src/fmt/*'
test -f "$dest/src/fmt/format.h"
echo "fetch_lammps_headers: headers of lammps $version in $dest/src"
