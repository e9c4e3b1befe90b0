#!/bin/sh
# Cloud comparison beside CloudCompare on two scans of one generated office floor
# (compare_bench: 1.5 cm noise, 0.5 % strays, B turned 2 deg and shifted ~11 cm):
#   C2C  POINTS_C2C vs POINTS_C2C (default 10 M): traverse compare A B (nearest) and
#        CloudCompare -O B -O A -C2C_DIST (B compared to the reference A);
#   ICP  POINTS_ICP vs POINTS_ICP (default 1 M): traverse compare A B --register --no-coarse
#        (ICP from B as it lies, then C2C; the generated floor is symmetric under a half turn,
#        so the plane-based coarse step may pick the turned solution) and CloudCompare -O B -O A
#        -ICP (also from B as it lies).
# Each run's wall time and peak memory come from /usr/bin/time -v; the result check is the
# mean distance (C2C) and the RMSE (ICP). Files go to /tmp/traverse-compare-bench.
# Usage: tests/bench/analysis/run.sh [BUILD_DIR] [POINTS_C2C] [POINTS_ICP]
set -e
SRC=$(cd "$(dirname "$0")/../../.." && pwd)
BUILD=${1:-$SRC/build}
C2C=${2:-10000000}
ICP=${3:-1000000}
DATA=/tmp/traverse-compare-bench
mkdir -p "$DATA"
ninja -C "$BUILD" -j2 compare_bench traverse >/dev/null
T="$BUILD/gui/traverse"
# run NAME CMD...: prints "NAME: S s, MB MB" and keeps the output in $DATA/NAME.log
run() {
  name=$1; shift
  /usr/bin/time -v "$@" >"$DATA/$name.log" 2>&1 || { echo "$name failed:"; tail -3 "$DATA/$name.log"; }
  wall=$(grep 'Elapsed (wall clock)' "$DATA/$name.log" | awk '{print $NF}' |
         awk -F: '{ if (NF == 3) print $1 * 3600 + $2 * 60 + $3; else print $1 * 60 + $2 }')
  peak=$(grep 'Maximum resident' "$DATA/$name.log" | awk '{printf "%.0f", $NF / 1024}')
  echo "$name $wall $peak" >>"$DATA/figures"
  printf '%-22s %8.2f s %7s MB\n' "$name" "$wall" "$peak"
}
CC="env QT_QPA_PLATFORM=offscreen CloudCompare -SILENT -NO_TIMESTAMP -AUTO_SAVE OFF"
rm -f "$DATA/figures"
for size in "$C2C" "$ICP"; do
  [ -f "$DATA/a$size.ply" ] || "$BUILD/tests/bench/analysis/compare_bench" --points "$size" \
    --write-a "$DATA/a$size.ply" --write-b "$DATA/b$size.ply"
done
if ! command -v CloudCompare >/dev/null; then echo "CloudCompare not installed: its runs skipped"; fi
echo "C2C $C2C vs $C2C points (nearest neighbour)"
run traverse-c2c "$T" compare "$DATA/a$C2C.ply" "$DATA/b$C2C.ply" --out "$DATA/c2c.json"
command -v CloudCompare >/dev/null && run cc-open-c2c $CC -O "$DATA/b$C2C.ply" -O "$DATA/a$C2C.ply"
command -v CloudCompare >/dev/null && run cc-c2c $CC -O "$DATA/b$C2C.ply" -O "$DATA/a$C2C.ply" -C2C_DIST
echo "ICP $ICP vs $ICP points"
run traverse-icp "$T" compare "$DATA/a$ICP.ply" "$DATA/b$ICP.ply" --out "$DATA/icp.json" --register --no-coarse
command -v CloudCompare >/dev/null && run cc-icp $CC -O "$DATA/b$ICP.ply" -O "$DATA/a$ICP.ply" -ICP
echo "results:"
python3 - "$DATA" <<'PY'
import json, re, sys, os
d = sys.argv[1]
fig = {l.split()[0]: (float(l.split()[1]), l.split()[2]) for l in open(d + "/figures")}
c2c = json.load(open(d + "/c2c.json"))["distances"]
icp = json.load(open(d + "/icp.json"))["registration"]
print("traverse C2C mean %.4f m; ICP rmse %.4f m (then C2C mean %.4f m)" % (
    c2c["mean"], icp["rmse"], json.load(open(d + "/icp.json"))["distances"]["mean"]))
def grab(name, pattern):
    p = d + "/" + name + ".log"
    m = re.search(pattern, open(p).read()) if os.path.exists(p) else None
    return m.group(1) if m else "?"
if "cc-c2c" in fig:
    print("CloudCompare C2C mean %s m; ICP RMS %s m" % (
        grab("cc-c2c", r"Mean distance = ([0-9.]+)"), grab("cc-icp", r"RMS: ([0-9.]+)")))
    for op in ("c2c", "icp"):
        ours, cc = fig["traverse-" + op][0], fig["cc-" + op][0]
        print("%s: traverse %.2f s / CloudCompare %.2f s = %.2fx (CloudCompare's open alone %.2f s)" % (
            op.upper(), ours, cc, ours / cc, fig.get("cc-open-c2c", (0,))[0]))
PY
