// levelMap on synthetic sweeps: a floor seen only as a sparse far patch, fewer points than a
// dense table top nearer the sensor, is still the floor (the lowest plane at least 30 % as
// wide as the widest), with no point count it has to reach by luck.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slam/Levelling.hpp"

namespace traverse::slam::internal {
namespace {

// A level patch at height z over [x0, x0 + w] x [y0, y0 + d], `step` apart, with a fixed
// +-3 mm ripple (sensor noise) so no cell is exactly flat.
void addPatch(SweepPoints& s, double x0, double y0, double w, double d, double z, double step) {
  int i = 0;
  for (double x = x0; x < x0 + w; x += step) {
    for (double y = y0; y < y0 + d; y += step, ++i) {
      s.points.emplace_back(x, y, z + 0.003 * std::sin(1.7 * i));
      s.time.push_back(0.0f);
    }
  }
}

TEST(Levelling, ASparseFarFloorBeatsADenseTableTop) {
  SweepPoints sweep;
  addPatch(sweep, 6.0, -1.5, 3.0, 3.0, -2.0, 0.1);   // floor 6-9 m ahead: 900 points, 36 cells
  addPatch(sweep, 1.0, 1.0, 2.0, 1.0, -1.25, 0.02);  // table top: 5,000 points, 8 cells
  const std::vector<const SweepPoints*> sweeps{&sweep};
  const std::vector<Eigen::Isometry3d> poses{Eigen::Isometry3d::Identity()};
  const auto level = levelMap(sweeps, poses, poses, {0.0}, 0.1, nullptr);
  // Before: planes were only sought while 1,000 points were left, so once the table top was
  // taken the floor was never a candidate, and the table top was levelled on (1.25 m).
  EXPECT_EQ(level.method, "floor");
  EXPECT_NEAR(level.sensorHeight, 2.0, 0.005);
  EXPECT_LT(level.tiltDeg, 0.1);
}

}  // namespace
}  // namespace traverse::slam::internal
