#pragma once
// One survey epoch as change detection reads it: the cloud and, per point, where it was
// measured from (so that the free space the epoch saw can be traced along its rays).
//
// Accepted inputs (loadEpoch):
//  - a SLAM output folder (`traverse slam --out DIR`): DIR/cloud.ply with a pose_id per point
//    and DIR/posetree.json; when DIR/trajectory.tum is there too, a keyframe's viewpoint is the
//    mean sensor position over its sweeps (within half a keyframe spacing, 0.5 m by default,
//    of the real sensor), else the keyframe's first pose;
//  - a cloud file with a pose_id field whose folder holds posetree.json (and trajectory.tum).
// Frames: the epoch's own map frame; viewpoints are relative to cloud.origin like positions.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::changes {

struct Epoch {
  std::string source;                      // what was loaded (for messages)
  PointCloud cloud;                        // positions relative to cloud.origin
  std::vector<Eigen::Vector3f> viewpoint;  // per point, relative to cloud.origin
};

// Errors (one sentence): a missing folder or file, a folder without a SLAM result, a cloud
// without pose ids, a pose tree missing a pose of the cloud, an empty cloud, non-finite points.
Result<Epoch> loadEpoch(const std::string& path, const Progress& progress = Progress::none());

// An epoch from a cloud and its viewpoints given directly (tests, other front ends); the same
// checks as loadEpoch (non-empty, finite, one viewpoint per point).
Result<Epoch> makeEpoch(PointCloud cloud, std::vector<Eigen::Vector3f> viewpoint,
                        const std::string& source);

}  // namespace traverse::changes
