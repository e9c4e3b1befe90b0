#pragma once
// A simulated survey of seed 000's case study 1 (corridor-55m) shared by the measure tests:
// its labelled reference cloud (gt_cloud.ply, no noise beyond the 2 cm sampling) and
// truth.json, simulated once per test program.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"

namespace traverse::measure::test {

struct TruthEntry {
  std::string name;
  double value = 0, measured = 0, height = 0;
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
};

struct Corridor {
  std::string dir;        // the simulation's output folder
  std::string cloudPath;  // dir/gt_cloud.ply
  PointCloud cloud;
  std::vector<TruthEntry> truth;
  const TruthEntry& entry(const std::string& name) const;
};

// Simulates on first use (fails the calling test when the simulation fails).
const Corridor& corridor();

}  // namespace traverse::measure::test
