#!/usr/bin/env bash
# Configures and builds Traverse into build/ (or $TRAVERSE_BUILD_DIR) with ccache.
# Usage: installer/build.sh [extra cmake args...]
# With TRAVERSE_PRESET=NAME it configures and builds CMakePresets.json's NAME instead (its
# folder and targets), with the same ccache setup.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRAVERSE_BUILD_DIR:-$root/build}"
# ccache: relative paths below the clone's root, so a fresh clone elsewhere hits the cache.
export CCACHE_BASEDIR="$root"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
export CCACHE_NOHASHDIR=1
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
jobs="${TRAVERSE_JOBS:-$(nproc)}"
if [ -n "${TRAVERSE_PRESET:-}" ]; then
  cd "$root"
  cmake --preset "$TRAVERSE_PRESET" "$@"
  cmake --build --preset "$TRAVERSE_PRESET" -j "$jobs"
else
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
  cmake --build "$build" -j "$jobs"
fi
command -v ccache >/dev/null && ccache -s | grep -Ei "hits|misses" | head -n 3 || true
