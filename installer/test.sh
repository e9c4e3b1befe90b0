#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs the whole test suite
# (unit, integration on real files, interop with python3-rosbag, GUI under Xvfb, fuzz replays),
# then the fuzz replays again built with ASan + UBSan.
# Usage: installer/test.sh [ctest args...]   e.g. installer/test.sh -L unit
# With ctest arguments only those tests run (no sanitized replays, unless
# TRAVERSE_SANITIZED_REPLAYS=1); TRAVERSE_SANITIZED_REPLAYS=0 leaves them out of a whole run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRAVERSE_BUILD_DIR:-$root/build}"
# Real sample files live beside the clone in ../shared/data/real. The tests take the folder
# from the build's configuration (ctest's ENVIRONMENT), so it is passed to CMake as well:
# TRAVERSE_SHARED_DATA=DIR installer/test.sh works for a clone anywhere.
export TRAVERSE_SHARED_DATA="${TRAVERSE_SHARED_DATA:-$root/../shared/data/real}"
export TZ=UTC
if [ ! -d "$TRAVERSE_SHARED_DATA" ]; then
  echo "test: sample data not found at $TRAVERSE_SHARED_DATA (set TRAVERSE_SHARED_DATA)" >&2
  exit 2
fi
"$root/installer/install-deps.sh"
"$root/installer/build.sh" -DTRAVERSE_SHARED_DATA="$TRAVERSE_SHARED_DATA"
sanitized="${TRAVERSE_SANITIZED_REPLAYS:-$([ $# -eq 0 ] && echo 1 || echo 0)}"
rc=0
(cd "$build" && ctest --output-on-failure -j "${TRAVERSE_TEST_JOBS:-2}" --timeout 900 "$@") || rc=$?
if [ "$sanitized" = 1 ]; then
  # The plain build's replays fail only on a crash. These are the same replays (same seeds,
  # same mutations) built with ASan + UBSan in build-sanitize/, where an overread, a leak or
  # undefined behaviour fails them too. Only the eight replay targets and the libraries they
  # parse with are built there, at -O1 -g1 (a third of -O2 -g's compile time; ccache keeps
  # them between runs).
  echo "== test: fuzz replays under ASan + UBSan (build-sanitize/)"
  start=$SECONDS
  TRAVERSE_PRESET=fuzz-replays-sanitized "$root/installer/build.sh" \
    -DTRAVERSE_SHARED_DATA="$TRAVERSE_SHARED_DATA"
  (cd "$root" && ctest --preset fuzz-replays-sanitized) || rc=$?
  echo "== test: sanitized fuzz replays took $((SECONDS - start)) s (build and run)"
fi
exit $rc
