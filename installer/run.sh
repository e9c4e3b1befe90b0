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
capture="$root/resources/demo/vlp16_gps_mrpt.pcap"
out="${TRAVERSE_DEMO_OUT:-$root/out/demo}"
mkdir -p "$out"

echo "== traverse simulate: a walk with a backpack VLP-16 through the lab of seed 003 (13.0 x 5.5 x 2.3 m)"
"$traverse" simulate lab-13m --rig backpack-vlp16 --out "$out/lab" --duration 12 --seed 1
echo "== traverse info: the recording, as rosbag info prints it"
"$traverse" info "$out/lab/recording.bag" | tee "$out/lab/recording_info.txt"
echo "== traverse convert: a real VLP-16 capture (bundled) decoded into points"
"$traverse" info "$capture" | tee "$out/capture_info.txt"
"$traverse" convert "$capture" "$out/vlp16_capture.las"

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -z "${TRAVERSE_HEADLESS:-}" ]; then
  echo "== opening the window: the lab's reference survey and its recorded sweeps"
  exec "$traverse" "$out/lab/gt_cloud.ply" "$out/lab/recording.bag"
fi
echo
echo "No display: ran the demo headless. Outputs are in $out:"
find "$out" -type f -printf "  %p  (%s bytes)\n" | sort
echo "Open them in the window with: $traverse $out/lab/gt_cloud.ply $out/lab/recording.bag"
