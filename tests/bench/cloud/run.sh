#!/bin/sh
# Builds cloud_bench and prints the cloud I/O table (10 M points) and the 30 M point PLY
# peak-memory figure. Files go to /tmp/traverse-cloud-bench (about 1 GB; removed at the end).
# Usage: tests/bench/cloud/run.sh [BUILD_DIR]
set -e
SRC=$(cd "$(dirname "$0")/../../.." && pwd)
BUILD=${1:-/tmp/traverse-cloud-bench-build}
DATA=/tmp/traverse-cloud-bench
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S "$SRC" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRAVERSE_BUILD_GUI=OFF >/dev/null
fi
ninja -C "$BUILD" -j2 cloud_bench >/dev/null
"$BUILD/tests/bench/cloud/cloud_bench" --points 10000000 --dir "$DATA"
rm -f "$DATA"/*.ply "$DATA"/*.pcd "$DATA"/*.las
"$BUILD/tests/bench/cloud/cloud_bench" --peak 30000000 --dir "$DATA"
rm -rf "$DATA"
