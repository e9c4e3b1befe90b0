#pragma once
// The scene's named dimensions measured on its geometry, and truth.json.
//
// Each TruthDimension is measured as a surveyor does on a section: from (at, floor +
// height) a ray along +axis and one along -axis to the first surfaces; the two hit points
// are the dimension's ends. A scene is consistent when every measured value equals the
// published one (SceneTest checks this for every built-in scene to 1 mm).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "sim/RayCaster.hpp"
#include "sim/Scene.hpp"

namespace traverse::sim {

struct MeasuredDimension {
  TruthDimension truth;
  bool complete = false;  // both rays hit a surface
  double measured = 0.0;  // [m] distance between the ends, 0 when incomplete
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  // [m] world
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
};

std::vector<MeasuredDimension> measureTruth(const Scene& scene, const RayCaster& caster);

// truth.json: {"scene", "source", "floorZ", "ceilingHeight", "frame", "dimensions": [{name,
// value, measured, height, from, to, axis, source}], "epoch", "epochs", "changes": [{name,
// class, action ("added" | "removed"), epoch, box {min, max}}]}; heights are above the floor
// top [m]; changes are every change from epoch 1 to the scene's epoch (empty at epoch 1).
std::string truthJson(const Scene& scene, const std::vector<MeasuredDimension>& dims);

}  // namespace traverse::sim
