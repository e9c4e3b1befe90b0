#!/bin/sh
# Prints the bag read-throughput table (Traverse vs python3-rosbag).
# Usage: tests/bench/bag/run.sh [BUILD_DIR] [--mb N] [--dir DIR]
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
[ $# -gt 0 ] && shift
exec "$build/tests/bench/bag/bench_bag" --script "$here/rosbag_read.py" "$@"
