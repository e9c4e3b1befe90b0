// Plane-to-plane distances (what the Planes dock shows for two selected rows) and planes.json.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "segment/PlanePair.hpp"
#include "segment/PlanesJson.hpp"

namespace traverse::segment {
namespace {

TEST(PlanePair, ParallelPlanesGiveTheirOffsetDifference) {
  const auto same = planePairDistance({1, 0, 0}, 0.0, {1, 0, 0}, 5.5);
  EXPECT_TRUE(same.parallel);
  EXPECT_NEAR(same.distance, 5.5, 1e-12);
  EXPECT_NEAR(same.angleDeg, 0.0, 1e-9);
  // Opposite normals: x = 1 and -x = 2 (x = -2) are 3 m apart.
  const auto opposite = planePairDistance({1, 0, 0}, 1.0, {-1, 0, 0}, 2.0);
  EXPECT_TRUE(opposite.parallel);
  EXPECT_NEAR(opposite.distance, 3.0, 1e-12);
  // Unnormalised normals are normalised with their offsets.
  EXPECT_NEAR(planePairDistance({2, 0, 0}, 2.0, {1, 0, 0}, 4.0).distance, 3.0, 1e-12);
}

TEST(PlanePair, WithinTheToleranceIsParallelBeyondItNot) {
  const double a = 1.5 * M_PI / 180;
  const Eigen::Vector3d tilted(std::cos(a), std::sin(a), 0);
  const auto close = planePairDistance({1, 0, 0}, 0.0, tilted, 13.0, 2.0);
  EXPECT_TRUE(close.parallel);
  EXPECT_NEAR(close.angleDeg, 1.5, 1e-9);
  EXPECT_NEAR(close.distance, 13.0, 1e-12);
  const auto strict = planePairDistance({1, 0, 0}, 0.0, tilted, 13.0, 1.0);
  EXPECT_FALSE(strict.parallel);
  EXPECT_EQ(strict.distance, 0.0);
  const auto wallAndFloor = planePairDistance({1, 0, 0}, 0.0, {0, 0, 1}, 2.3);
  EXPECT_FALSE(wallAndFloor.parallel);
  EXPECT_NEAR(wallAndFloor.angleDeg, 90.0, 1e-9);
  EXPECT_FALSE(planePairDistance({0, 0, 0}, 0.0, {0, 0, 1}, 1.0).parallel);
}

TEST(PlanesJson, WorldFrameOffsetsAndKeys) {
  PlaneResult r;
  Plane p;
  p.planeClass = PlaneClass::Wall;
  p.normal = {1, 0, 0};
  p.d = 2.0;
  p.inliers = 10;
  p.hull = {{2, 0, 0}, {2, 1, 0}, {2, 1, 1}};
  r.planes.push_back(p);
  r.assigned = 10;
  const auto j = nlohmann::json::parse(planesJson(r, {100, 0, 0}, 12, PlaneSettings{}));
  EXPECT_EQ(j["points"], 12);
  EXPECT_EQ(j["planes"][0]["class"], "wall");
  EXPECT_DOUBLE_EQ(j["planes"][0]["d"].get<double>(), 102.0);
  EXPECT_DOUBLE_EQ(j["planes"][0]["hull"][1][0].get<double>(), 102.0);
}

}  // namespace
}  // namespace traverse::segment
