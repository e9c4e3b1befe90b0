#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, and runs Traverse on the
# bundled demo. With a display it opens the window; without one it runs the demo headless
# and prints where the outputs are.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRAVERSE_BUILD_DIR:-$root/build}"
"$root/installer/install-deps.sh"
"$root/installer/build.sh"
traverse="$build/gui/traverse"
demo="$root/resources/demo/vlp16_gps_mrpt.pcap"
out="${TRAVERSE_DEMO_OUT:-$root/out/demo}"
mkdir -p "$out"

echo "== traverse info (the bundled VLP-16 capture)"
"$traverse" info "$demo" | tee "$out/capture_info.txt"
echo "== traverse convert: decode every packet into points"
"$traverse" convert "$demo" "$out/vlp16_sweeps.ply"
"$traverse" convert "$out/vlp16_sweeps.ply" "$out/vlp16_sweeps.las"
"$traverse" info "$out/vlp16_sweeps.las" | tee "$out/cloud_info.txt"

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -z "${TRAVERSE_HEADLESS:-}" ]; then
  echo "== opening the window"
  exec "$traverse" "$out/vlp16_sweeps.ply"
fi
echo
echo "No display: ran the demo headless. Outputs are in $out:"
ls -l "$out"
echo "Open them in the window with: $traverse $out/vlp16_sweeps.ply"
