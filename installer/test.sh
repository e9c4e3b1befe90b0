#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs the whole test suite
# (unit, integration on real files, interop with python3-rosbag, GUI under Xvfb, fuzz replays).
# Usage: installer/test.sh [ctest args...]   e.g. installer/test.sh -L unit
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRAVERSE_BUILD_DIR:-$root/build}"
"$root/installer/install-deps.sh"
"$root/installer/build.sh"
# Real sample files live beside the clone in ../shared/data/real.
export TRAVERSE_SHARED_DATA="${TRAVERSE_SHARED_DATA:-$root/../shared/data/real}"
export TZ=UTC
if [ ! -d "$TRAVERSE_SHARED_DATA" ]; then
  echo "test: sample data not found at $TRAVERSE_SHARED_DATA (set TRAVERSE_SHARED_DATA)" >&2
  exit 2
fi
cd "$build"
ctest --output-on-failure -j "${TRAVERSE_TEST_JOBS:-2}" --timeout 900 "$@"
