// Least-squares planes on noisy samples of known planes, far from the origin too.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "spatial/PlaneFit.hpp"

namespace traverse::spatial {
namespace {

TEST(PlaneFit, RecoversATiltedWallFarFromTheOriginWithItsNoise) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::normal_distribution<double> noise(0.0, 0.01);  // 1 cm
  const Eigen::Vector3d n = Eigen::Vector3d(1.0, 0.2, 0.05).normalized();
  const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
  const Eigen::Vector3d origin(5000.0, -3000.0, 120.0);  // a projected coordinate system
  std::vector<Eigen::Vector3f> points;
  PlaneMoments m;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d p = origin + u(rng) * a + u(rng) * b + noise(rng) * n;
    m.add(p);
    points.push_back(p.cast<float>());
  }
  const PlaneFit f = m.fit();
  ASSERT_TRUE(f.valid());
  EXPECT_GT(std::abs(f.normal.dot(n)), std::cos(0.2 * M_PI / 180.0));
  EXPECT_NEAR(f.distance(origin), 0.0, 0.002);  // the plane passes through the wall's centre
  EXPECT_NEAR(f.rms(), 0.01, 0.001);
  EXPECT_TRUE(f.planar());
  EXPECT_EQ(f.count, 5000u);
  // The float overload gives the same plane (floats far out lose ~0.5 mm).
  const PlaneFit g = fitPlane(points);
  EXPECT_GT(std::abs(g.normal.dot(n)), std::cos(0.5 * M_PI / 180.0));
  EXPECT_NEAR(std::abs(g.distance(origin)), 0.0, 0.002);
}

TEST(PlaneFit, ALineOrTooFewPointsIsNoPlane) {
  PlaneMoments two;
  two.add(Eigen::Vector3d(0, 0, 0));
  two.add(Eigen::Vector3d(1, 0, 0));
  EXPECT_FALSE(two.fit().valid());
  PlaneMoments line;
  for (int i = 0; i < 100; ++i) line.add(Eigen::Vector3d(0.01 * i, 0.0, 1e-4 * (i % 3)));
  EXPECT_FALSE(line.fit().planar());
  PlaneMoments merged, halfA, halfB;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(0.1 * i, 0.07 * (i % 7), 2.0);
    (i % 2 ? halfA : halfB).add(p);
    merged.add(p);
  }
  halfA.add(halfB);
  EXPECT_EQ(halfA.count(), merged.count());
  EXPECT_NEAR(halfA.fit().d, merged.fit().d, 1e-9);
  EXPECT_NEAR(std::abs(halfA.fit().normal.z()), 1.0, 1e-9);
}

}  // namespace
}  // namespace traverse::spatial
