#!/bin/sh
# `traverse index` on a generated building (binary PLY: x y z double, intensity, rgb, time,
# label; 35 bytes a point) of 1, 10 and 30 M points: wall time, CPU time and peak resident
# memory from /usr/bin/time -v, against the budget given with --memory. The PLY and the EPT
# go to a temporary folder in the build tree and are deleted after each size.
# Peers: none can be run here. PDAL (writers.ept_addon, and entwine) and PotreeConverter are
# not in Debian 12, and CloudCompare cannot write EPT.
# Usage: tests/bench/octree/run.sh [BUILD_DIR] [MEMORY_MB] [SIZES...]
set -e
SRC=$(cd "$(dirname "$0")/../../.." && pwd)
BUILD=${1:-$SRC/build}
MEMORY=${2:-2048}
shift 2 2>/dev/null || shift $#
SIZES=${*:-1000000 10000000 30000000}
ninja -C "$BUILD" -j2 octree_bench_gen traverse >/dev/null
DATA=$(mktemp -d "$BUILD/octree-bench.XXXXXX")
trap 'rm -rf "$DATA"' EXIT
echo "traverse index --memory $MEMORY on $(nproc) cores"
for n in $SIZES; do
  "$BUILD/tests/bench/octree/octree_bench_gen" "$n" "$DATA/building.ply"
  size=$(du -m "$DATA/building.ply" | cut -f1)
  sync
  /usr/bin/time -v "$BUILD/gui/traverse" index "$DATA/building.ply" --out "$DATA/ept" \
    --memory "$MEMORY" >"$DATA/out.txt" 2>"$DATA/time.txt"
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$DATA/time.txt")
  user=$(sed -n 's/.*User time (seconds): //p' "$DATA/time.txt")
  sys=$(sed -n 's/.*System time (seconds): //p' "$DATA/time.txt")
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$DATA/time.txt")
  nodes=$(sed -n 's/.*: \([0-9]*\) nodes.*/\1/p' "$DATA/out.txt")
  ept=$(du -m "$DATA/ept" | tail -1 | cut -f1)
  buckets=$(sed -n 's/.*; \(largest bucket .*\)/\1/p' "$DATA/out.txt")
  printf '%9d points (PLY %5d MB): wall %8s, cpu %6.1f s, peak RSS %5d MB (budget %d MB), %6d nodes, EPT %5d MB; %s\n' \
    "$n" "$size" "$wall" "$(echo "$user + $sys" | bc)" "$((rss / 1024))" "$MEMORY" "$nodes" "$ept" "$buckets"
  rm -rf "$DATA/ept" "$DATA/building.ply"
done
