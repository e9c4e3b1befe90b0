#pragma once
// SLAM Post-process for the backpack-vlp16 profile (seed 000 section 2.1, DESIGN §4).
//
//   auto result = slam::runSlam(config, "out/", progress);
//
// 1. read     every PointCloud2 sweep of the selected intervals; per-ring features
//             (planar / angular, PCA normals) and a voxel-downsampled set of all points.
// 2. coarse   step 1: features registered scan-to-local-map with constant-velocity
//             prediction and motion correction (every `coarseStride`-th sweep).
// 3. refine   step 2: all (downsampled) points, point-to-plane ICP against the local map in
//             `refineWindow`-second windows, seeded by step 1's relative motion and deskew.
// 4. output   every sweep re-read, deskewed with the refined trajectory, voxel-filtered
//             into the map frame: trajectory.tum, trajectory_coarse.tum (step 1), cloud.ply,
//             posetree.json, report.json; reflection ghosts behind glass found and moved
//             into reflections.ply and the traces of people walking through into
//             moving.ply (removeReflections; filters/Reflections.hpp), the panes and the
//             counts in report.json.
// Loss detection (both steps): motion a walking operator cannot make, gaps, degenerate or
// poorly matched sweeps. With `lossDetection` the sweep is re-registered against the trusted
// map from several initial guesses after a passthrough filter; the report lists each loss.
//
// Frames: the trackers work in the sensor frame of the first processed sweep; the outputs
// (and SlamResult) are in the levelled map frame: z up, z = 0 on the floor under the start,
// x and y zero at the first pose, its heading kept (slam/Levelling.hpp; with levelMap off,
// the first sweep's frame). Poses are T_map_sensor stamped with the PointCloud2 header times
// (sweep start). With an IMU in the bag its gyro predicts and de-skews the rotations.
// Single job per call; uses up to 2 threads. Progress: report()/cancelled() between sweeps;
// a cancelled run returns Error::cancelled() and writes nothing.
#include <cstdint>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "filters/Reflections.hpp"
#include "images/ImageChoice.hpp"
#include "slam/SlamConfig.hpp"

namespace traverse::slam {

struct SlamLoss {
  double time = 0.0;      // [s] from the recording start
  double stamp = 0.0;     // [s] header time of the sweep
  std::string step;       // "coarse" or "refine"
  std::string reason;     // one sentence: what was implausible
  bool recovered = false;
  double fitness = 0.0;   // of the final registration of that sweep
  double duration = 0.0;  // [s] a stretch of consecutive degenerate sweeps (0: one sweep)
};

struct SlamStepTime {
  std::string step;
  double seconds = 0.0;  // wall time
};

struct SlamWindow {  // one step-2 window
  double from = 0.0, to = 0.0;  // [s] from the recording start
  std::size_t sweeps = 0;
  double meanRmse = 0.0;        // [m] point-to-plane residual
  double meanFitness = 0.0;
  double minConstraint = 0.0;
};

struct SlamKeyframe {
  std::uint32_t id = 0;
  StampedPose pose;              // T_map_sensor at the keyframe's sweep
  std::size_t firstSweep = 0, lastSweep = 0;  // processed sweeps it owns (inclusive)
  std::size_t firstPoint = 0, pointCount = 0; // its range in cloud.ply
  // Per camera, the least-blurred frame taken during its sweeps (or within 0.5 s of them),
  // with every candidate's focus score (images/ImageSelection.hpp); empty without cameras.
  std::vector<images::ImageChoice> images;
};

struct SlamReport {
  std::string topic;
  double recordingStart = 0.0;     // [s] ROS time of the bag's first message
  double recordingDuration = 0.0;  // [s]
  double processedDuration = 0.0;  // [s] of recording covered by processed sweeps
  std::vector<SlamInterval> intervals;  // as processed (after the fixed split and skip)
  std::size_t sweepsProcessed = 0;
  std::size_t coarseSweeps = 0;
  double planarPerSweep = 0.0, angularPerSweep = 0.0;  // step-1 features
  std::vector<SlamStepTime> timings;
  double totalSeconds = 0.0;
  double sweepsPerSecond = 0.0;
  double realTimeFactor = 0.0;  // recording seconds processed per wall second
  std::vector<SlamLoss> losses;
  bool lostTrack = false;       // a loss was not recovered
  double meanRmse = 0.0, maxRmse = 0.0, meanFitness = 0.0, minConstraint = 0.0;  // step 2
  std::vector<SlamWindow> windows;
  std::size_t cloudPoints = 0;
  std::size_t reflectionPoints = 0;  // reflection ghosts moved to reflections.ply
  std::size_t movingPoints = 0;      // people walking through, moved to moving.ply
  std::vector<filters::GlassPane> glass;  // the panes behind which they were found
  std::vector<std::string> files;
  std::string recordingKind;      // "ROS 1 bag", "ROS 2 bag (mcap)", "pcap capture", ...
  std::vector<std::string> warnings;  // what the user should know about the input
  std::string imuTopic;           // IMU used for prediction and de-skew (empty: none)
  std::string levelling;          // how the outputs were levelled: floor, imu or none
  double levelTiltDeg = 0.0;      // [deg] rotation that levelled the first sweep's frame
  double imuToFloorDeg = 0.0;     // [deg] between the IMU's gravity and the floor's normal
  double sensorHeight = 0.0;      // [m] first pose above the floor (levelling "floor")
};

struct SlamResult {
  Trajectory trajectory;  // step 2, one pose per processed sweep
  Trajectory coarse;      // step 1
  std::vector<SlamKeyframe> keyframes;
  SlamReport report;
};

// Runs the whole post-process and writes the four outputs into `outDir` (created).
Result<SlamResult> runSlam(const SlamConfig& config, const std::string& outDir,
                           const Progress& progress = Progress::none());

// report.json text: the report plus the full configuration.
std::string reportJson(const SlamReport& report, const SlamConfig& config);

}  // namespace traverse::slam
