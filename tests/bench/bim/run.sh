#!/bin/sh
# Scan to BIM on the largest seed building (issue 14's benchmark): corridor-110m (seed 000
# case study 4, 110.19 m with a glass side wall and a room) walked with the backpack, processed
# by `traverse slam`, then `traverse floorplan` on the SLAM's cloud.ply with its pose tree and
# `traverse export` of the plan to IFC4 (checked), DXF, SVG and GLB. Each step's wall time,
# CPU time (user + sys: what a loaded machine changes least) and peak memory come from
# /usr/bin/time -v; the plan's counts are printed as a result check. Files go to
# /tmp/traverse-bim-bench (the session and SLAM result are kept for a rerun: delete the
# folder after a simulator or SLAM change).
# Usage: tests/bench/bim/run.sh [BUILD_DIR] [SECONDS]   (SECONDS: the walk, default the whole path)
set -e
SRC=$(cd "$(dirname "$0")/../../.." && pwd)
BUILD=${1:-$SRC/build}
SECONDS_WALK=${2:-}
DATA=/tmp/traverse-bim-bench
mkdir -p "$DATA"
ninja -C "$BUILD" -j2 traverse >/dev/null
T="$BUILD/gui/traverse"
# run NAME CMD...: prints "NAME: wall s, cpu s, peak MB" and keeps the output in $DATA/NAME.log
run() {
  name=$1; shift
  /usr/bin/time -v "$@" >"$DATA/$name.log" 2>&1 || { echo "$name failed:"; tail -3 "$DATA/$name.log"; exit 1; }
  wall=$(grep 'Elapsed (wall clock)' "$DATA/$name.log" | awk '{print $NF}' |
         awk -F: '{ if (NF == 3) print $1 * 3600 + $2 * 60 + $3; else print $1 * 60 + $2 }')
  cpu=$(awk -F': ' '/User time|System time/ {s += $2} END {print s}' "$DATA/$name.log")
  peak=$(grep 'Maximum resident' "$DATA/$name.log" | awk '{printf "%.0f", $NF / 1024}')
  printf '%-10s %8.1f s wall %8.1f s cpu %7s MB peak\n' "$name" "$wall" "$cpu" "$peak"
}
if [ ! -f "$DATA/session/recording.bag" ]; then
  rm -rf "$DATA/session"
  run simulate "$T" simulate corridor-110m --out "$DATA/session" --no-cameras --seed 1 \
    ${SECONDS_WALK:+--duration "$SECONDS_WALK"}
fi
if [ ! -f "$DATA/slam/cloud.ply" ]; then
  rm -rf "$DATA/slam"
  run slam "$T" slam "$DATA/session/recording.bag" --out "$DATA/slam"
fi
points=$("$T" info "$DATA/slam/cloud.ply" | awk '/points/ {print; exit}')
echo "cloud.ply: $points"
run floorplan "$T" floorplan "$DATA/slam" --out "$DATA/plan.json"
grep '^floor plan' "$DATA/floorplan.log" || true
run export "$T" export "$DATA/plan.json" --ifc "$DATA/model.ifc" --dxf "$DATA/plan.dxf" \
  --svg "$DATA/plan.svg" --glb "$DATA/model.glb"
grep -E '^(IFC4|DXF|SVG|GLB)' "$DATA/export.log" || true
