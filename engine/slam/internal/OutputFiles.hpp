#pragma once
// The output pieces every rig profile writes the same way (not a public API): pose-tree
// keyframes, posetree.json, and whole text files.
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "slam/Slam.hpp"

namespace traverse::slam::internal {

// Pose-tree nodes along `trajectory`: a new keyframe after config.keyframeDistance metres or
// config.keyframeAngleDeg degrees; each owns the poses up to the next (point ranges unset).
std::vector<SlamKeyframe> keyframesOf(const Trajectory& trajectory, const SlamConfig& config);

// What posetree.json says of its frame, e.g. {"map, levelled ...", "T_map_sensor", topic}.
struct PoseTreeFrame {
  std::string frame;  // the map frame, one phrase
  std::string pose;   // e.g. "T_map_sensor" (", quaternion x y z w" is appended)
  std::string topic;  // the primary sensor's topic
};
// posetree.json text: per keyframe id, pose, sweeps, points and images ({} without cameras).
std::string poseTreeJson(const std::vector<SlamKeyframe>& keyframes, const PoseTreeFrame& frame);

// Writes `text` and a newline to `path` (replacing it); an Io error naming the file.
Status writeText(const std::string& path, const std::string& text);

}  // namespace traverse::slam::internal
