#pragma once
// The simulated reference cloud of a built-in scene (the empty building: no people, no
// cameras, the backpack rig's visibility), for the plane tests and the planes CLI test.
#include <cstdint>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "sim/Simulator.hpp"

namespace traverse::test {

struct SceneReference {
  PointCloud cloud;
  std::vector<sim::MeasuredDimension> truth;
  sim::Scene scene;
};

// Fails the calling test (EXPECT) when the scene or its simulation cannot be made.
SceneReference sceneReference(const std::string& scene, std::uint64_t seed = 1);

}  // namespace traverse::test
