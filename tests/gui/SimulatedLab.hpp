#pragma once
// The window tests' simulated building: the reference cloud of seed 003's lab (lab-13m,
// 13.0 x 5.5 x 2.3 m, what a backpack-vlp16 walk with seed 3 could see) and its truth.
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "sim/Simulator.hpp"

namespace traverse::gui::test {

struct LabReference {
  PointCloud cloud;
  std::vector<sim::MeasuredDimension> truth;
};

Result<LabReference> simulateLabReference();

}  // namespace traverse::gui::test
