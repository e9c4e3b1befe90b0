#pragma once
// Shared pieces of the SLAM pipeline (not a public API).
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/Parallel.hpp"
#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "io/recording/Recording.hpp"
#include "slam/Features.hpp"
#include "slam/Icp.hpp"
#include "slam/ImuTrack.hpp"
#include "slam/Slam.hpp"

namespace traverse::slam::internal {

struct Sweep {
  double stamp = 0.0;         // [s] header time
  std::size_t message = 0;    // index among the topic's messages (output pass)
  int interval = 0;           // processing interval it belongs to
  SweepPoints planar, angular;  // step 1 features (sensor frame, raw)
  SweepPoints refine;           // step 2 points registered (sensor frame, raw)
  SweepPoints dense;            // every point at denseVoxel: what the maps are made of
};

struct Input {
  std::unique_ptr<Recording> recording;  // ROS 1 / ROS 2 bag, MCAP or pcap
  RecordingKind kind = RecordingKind::RosBag1;
  std::string topic;
  double recordingStart = 0.0, recordingDuration = 0.0;
  std::vector<SlamInterval> intervals;  // processed, seconds from the recording start
  std::vector<Sweep> sweeps;            // time order
  double period = 0.1;                  // [s] median time between sweeps
  std::string imuTopic;                 // empty: no IMU used
  ImuTrack imu;                         // sensor frame
};

FeatureSettings featureSettings(const SlamConfig& c);

// Opens the bag, chooses the topic, resolves the intervals and reads every selected sweep.
Result<Input> readInput(const SlamConfig& config, const Progress& progress);

// Calls `fn(sweepIndex, cloud)` for every selected sweep, in order, decoding the bag again.
Status forEachSweepCloud(const Input& input,
                         const std::function<Status(std::size_t, const PointCloud&)>& fn,
                         const Progress& progress);

using traverse::parallelFor;  // core/Parallel.hpp

// Motion `m` scaled by s (rotation angle and translation), s may exceed 1.
Eigen::Isometry3d scaleMotion(const Eigen::Isometry3d& m, double s);

// The sensor's motion over one sweep period at sweep k (T_start_next, for deskew()), from
// `tr`'s poses at sweeps k and k + 1 (else k - 1 and k; identity across a gap); `tr` holds
// one pose per sweep of `in`. What the cloud and the levelling de-skew with (SlamOutput.cpp).
Eigen::Isometry3d periodMotion(const Input& in, const Trajectory& tr, std::size_t k);

// Step 1 (coarse = true) or step 2 over `input.sweeps`; appends losses to `losses`.
struct TrackOutput {
  std::vector<Eigen::Isometry3d> poses;  // per sweep (NaN-free; coarse: only tracked ones)
  std::vector<bool> tracked;             // coarse: sweeps used (stride)
  std::vector<IcpResult> icp;
  std::vector<SlamWindow> windows;
};
Result<TrackOutput> trackCoarse(const Input& input, const SlamConfig& config,
                                std::vector<SlamLoss>& losses, const Progress& progress);
Result<TrackOutput> trackRefine(const Input& input, const SlamConfig& config,
                                const Trajectory& coarse, std::vector<SlamLoss>& losses,
                                const Progress& progress);

}  // namespace traverse::slam::internal
