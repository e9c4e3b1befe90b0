#include "Surveys.hpp"

#include <gtest/gtest.h>

#include "ScenePlans.hpp"
#include "bim/PlanModel.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::test {

std::vector<mesh::TriangleMesh> labModel(const std::string& path, int wall, double shift) {
  auto plan = seedPlan("lab-13m");
  if (shift != 0.0) {
    auto& w = plan.walls.at(static_cast<std::size_t>(wall));
    const Eigen::Vector2d u = (w.end - w.start).normalized();
    const Eigen::Vector2d n(-u.y(), u.x());
    w.start += n * shift;
    w.end += n * shift;
  }
  auto meshes = bim::planMeshes(plan);
  EXPECT_TRUE(meshes.ok());
  if (!meshes) return {};
  if (!path.empty()) {
    EXPECT_TRUE(mesh::writeMeshes(path, *meshes).ok());
  }
  return *meshes;
}

sim::SimulationSettings quickSettings(double duration) {
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.cameras.enabled = false;
  s.duration = duration;
  return s;
}

PointCloud worldSweeps(const sim::Session& session, std::size_t stride) {
  PointCloud out;
  for (std::size_t k = 0; k < session.sweepCount(); k += stride) {
    const auto sweep = session.sweep(k);
    for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
      const auto pose = session.groundTruth().at(sweep.startTime + sweep.cloud.time[i]);
      if (!pose) continue;
      out.positions.push_back(
          (pose->transform() * sweep.cloud.positions[i].cast<double>()).cast<float>());
    }
  }
  return out;
}

}  // namespace traverse::test
