#!/usr/bin/env bash
# The suite's figures do not depend on the CPU: the image-choice counts and a SLAM run's
# trajectory error and cloud are computed twice, once with Embree's best kernels for this
# CPU and once with its SSE2 kernels (what every x86-64 machine has), and must be equal to
# the printed digit. OpenCV's dispatch is narrowed the same way (OPENCV_CPU_DISABLE).
# Usage: same_figures.sh IMAGES_TESTS SLAM_TESTS
set -euo pipefail
export TRAVERSE_SCRATCH_TAG=isa  # own scratch folders: the same tests may run beside this one
images="$1"
slam="$2"
figures() {  # the CPU-independent lines of both tests' output
  "$images" --gtest_filter='ImageSelection.ChoosesTheKnownLeastBlurredFrameOnFourSimulatedSessions' |
    grep -E '^least-blurred frame chosen'
  "$slam" --gtest_filter='SlamRunTest.CorridorTrajectoryAndCloudMatchTheTruth' |
    grep -oE '^corridor-55m 24 s: ATE RMSE [0-9.e-]+ m \(max [0-9.e-]+\)|^cloud: [0-9]+ points, mean NN distance to gt_cloud [0-9.e-]+ m'
}
best="$(figures)"
sse2="$(TRAVERSE_EMBREE_ISA=sse2 OPENCV_CPU_DISABLE=AVX512_SKX,AVX2,FMA3,AVX,SSE4_2,SSE4_1,POPCNT,FP16 figures)"
echo "best kernels:"; echo "$best"
echo "SSE2 kernels:"; echo "$sse2"
if [ "$best" != "$sse2" ]; then
  echo "same_figures: the figures differ between Embree's best and SSE2 kernels" >&2
  exit 1
fi
[ "$(echo "$best" | wc -l)" -eq 3 ] || { echo "same_figures: a figure line is missing" >&2; exit 1; }
echo "same_figures: equal on both"
