#pragma once
// Pieces of the rover-2d pipeline shared by its .cpp files (not a public API).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "slam/SlamConfig.hpp"
#include "slam/rover/LineMap2d.hpp"
#include "slam/rover/PoseGraph2d.hpp"

namespace traverse::slam::rover::internal {

struct Scan {
  double stamp = 0.0;  // [s] header time (first beam)
  double angleMin = 0.0, angleIncrement = 0.0, timeIncrement = 0.0;
  double rangeMin = 0.0, rangeMax = 0.0;
  std::vector<float> ranges;
};

struct OdomSample {
  double time = 0.0;
  Pose2 pose;  // odom_from_base
};

struct RoverInput {
  std::string horizontalTopic, verticalTopic, odometryTopic;
  double recordingStart = 0.0, recordingDuration = 0.0;
  std::vector<SlamInterval> intervals;
  std::vector<Scan> horizontal, vertical;
  std::vector<OdomSample> odometry;
  // The vertical scanner's extrinsics T_h_v between the scans' frame_ids, where they came
  // from ("--rig PATH", "/tf_static in the bag", ...) and why a rig.json or the bag's tf
  // were not used (RoverExtrinsics.hpp).
  std::string horizontalFrame, verticalFrame;
  Eigen::Isometry3d horizontalFromVertical = Eigen::Isometry3d::Identity();
  std::string extrinsicsSource;
  std::vector<std::string> extrinsicsWarnings;
};

struct AssemblyStats {
  std::size_t measured = 0, densified = 0;  // cloud points before the voxel filter
  LoopStats loop;                           // the loop-closing pass over the track
};

Result<RoverInput> readRoverInput(const SlamConfig& config, const Progress& progress);

// Odometry pose at t (linear in x, y and yaw; clamped to the ends).
Pose2 odometryAt(const std::vector<OdomSample>& odom, double t);

}  // namespace traverse::slam::rover::internal
