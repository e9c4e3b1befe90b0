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

echo "== traverse simulate: a walk with a backpack VLP-16 and two webcams through the glass hall of seed 000 (24.57 x 14.94 m, people walking)"
"$traverse" simulate hall-glass --rig backpack-vlp16 --out "$out/hall" --duration 20 --seed 2
echo "== traverse info: the recording, as rosbag info prints it"
"$traverse" info "$out/hall/recording.bag" | tee "$out/hall/recording_info.txt"
echo "== traverse slam: the SLAM Post-process (trajectory, cloud without the glass's mirror images, pose tree with image pairs)"
"$traverse" slam "$out/hall/recording.bag" --out "$out/hall/result" --loss-detection \
  --name "glass hall demo" | tee "$out/hall/slam_summary.txt"
echo "== traverse convert: a real VLP-16 capture (bundled) decoded into points"
"$traverse" info "$capture" | tee "$out/capture_info.txt"
"$traverse" convert "$capture" "$out/vlp16_capture.las"

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -z "${TRAVERSE_HEADLESS:-}" ]; then
  echo "== opening the window: the SLAM result with its pose tree and each pose's image pair"
  echo "   (Acquire > Connect to Emulated Rig streams an emulated VLP-16 and Hokuyo on 127.0.0.1 into the Acquire dock)"
  exec "$traverse" "$out/hall/result"
fi
echo
echo "No display: ran the demo headless. Outputs are in $out:"
find "$out" -maxdepth 3 -type f ! -path "*/images/*" -printf "  %p  (%s bytes)\n" | sort
echo "  $out/hall/result/images/  ($(ls "$out/hall/result/images" | wc -l) chosen camera frames)"
echo "Open the result in the window with: $traverse $out/hall/result"
