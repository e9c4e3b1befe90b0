#!/bin/sh
# Cloud filters beside their peers on one generated 10 M point office floor: filter_bench
# (ours and PCL's in one process), then CloudCompare's command line on the same file
# (SOR k 16 sigma 1, and its spatial subsampling at 5 cm next to our --spacing), timed whole
# and minus CloudCompare's time to open the file. Files go to /tmp/traverse-filter-bench.
# Usage: tests/bench/filters/run.sh [BUILD_DIR] [POINTS]
set -e
SRC=$(cd "$(dirname "$0")/../../.." && pwd)
BUILD=${1:-$SRC/build}
POINTS=${2:-10000000}
DATA=/tmp/traverse-filter-bench
mkdir -p "$DATA"
ninja -C "$BUILD" -j2 filter_bench traverse >/dev/null
"$BUILD/tests/bench/filters/filter_bench" --points "$POINTS" --write "$DATA/floor.ply"
elapsed() { start=$(date +%s.%N); "$@" >/dev/null 2>&1; end=$(date +%s.%N); awk "BEGIN { print $end - $start }"; }
minus() { awk "BEGIN { print $1 - $2 }"; }
cc() { QT_QPA_PLATFORM=offscreen CloudCompare -SILENT -NO_TIMESTAMP -AUTO_SAVE OFF -O "$DATA/floor.ply" "$@"; }
if command -v CloudCompare >/dev/null; then
  open=$(elapsed cc)
  sor=$(elapsed cc -SOR 16 1.0)
  ss=$(elapsed cc -SS SPATIAL 0.05)
  ours_sor=$(elapsed "$BUILD/gui/traverse" filter "$DATA/floor.ply" --out "$DATA/o.ply" --sor 16,1)
  ours_ss=$(elapsed "$BUILD/gui/traverse" filter "$DATA/floor.ply" --out "$DATA/o.ply" --spacing 0.05)
  ours_open=$(elapsed "$BUILD/gui/traverse" filter "$DATA/floor.ply" --out "$DATA/o.ply" --random 1)
  printf 'CloudCompare (open %.2f s): SOR 16,1 %.2f s, spatial subsampling 5 cm %.2f s\n' \
    "$open" "$(minus "$sor" "$open")" "$(minus "$ss" "$open")"
  printf 'traverse filter (open+write %.2f s): --sor 16,1 %.2f s, --spacing 0.05 %.2f s\n' \
    "$ours_open" "$(minus "$ours_sor" "$ours_open")" "$(minus "$ours_ss" "$ours_open")"
else
  echo "CloudCompare not installed: its columns skipped"
fi
rm -rf "$DATA"
