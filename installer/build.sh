#!/usr/bin/env bash
# Configures and builds Traverse into build/ (or $TRAVERSE_BUILD_DIR) with ccache.
# Usage: installer/build.sh [extra cmake args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRAVERSE_BUILD_DIR:-$root/build}"
# ccache: relative paths below the clone's root, so a fresh clone elsewhere hits the cache.
export CCACHE_BASEDIR="$root"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
export CCACHE_NOHASHDIR=1
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
jobs="${TRAVERSE_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
cmake --build "$build" -j "$jobs"
command -v ccache >/dev/null && ccache -s | grep -Ei "hits|misses" | head -n 3 || true
