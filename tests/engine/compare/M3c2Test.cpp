// M3C2 on the lab-13m scene's reference cloud: two independent samplings of the building
// with 3 mm of noise each, one wall of B moved 2 cm into the room. The wall's cores must
// measure 2.0 +- 0.2 cm (the bound) and be significant; the unchanged floor not.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "SceneReference.hpp"
#include "compare/M3c2.hpp"

namespace traverse {
namespace {

TEST(M3c2, TwoCentimetreWallDisplacementMeasured) {
  const PointCloud ref = test::sceneReference("lab-13m").cloud;
  const double xmin = ref.bounds().min.x();
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  const auto onWall = [&](std::size_t i) { return ref.world(i).x() < xmin + 0.01; };
  PointCloud a, b;
  a.origin = b.origin = ref.origin;
  std::size_t wallPoints = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Eigen::Vector3f jitter(noise(rng), noise(rng), noise(rng));
    Eigen::Vector3f p = ref.positions[i] + jitter;
    if (i % 8 == 0) a.positions.push_back(p);
    if (i % 8 == 4) {
      if (onWall(i)) {
        p.x() += 0.02f;
        ++wallPoints;
      }
      b.positions.push_back(p);
    }
  }
  ASSERT_GT(wallPoints, 2000u) << "the lab's x = min wall";
  compare::M3c2Settings s;
  s.normalRadius = 0.25;
  s.projectionRadius = 0.10;
  s.maxDepth = 0.10;
  s.coreSpacing = 0.10;
  auto r = compare::m3c2(a, b, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  double sum = 0, lod = 0;
  std::size_t wall = 0, wallSignificant = 0, floor = 0, floorSignificant = 0;
  std::vector<double> wallDistances;
  for (std::size_t c = 0; c < r->cores.size(); ++c) {
    const float d = r->cores.scalar[c];
    if (std::isnan(d)) continue;
    const Eigen::Vector3d p = r->cores.world(c);
    if (p.x() < xmin + 0.01 && std::abs(r->normal[c].x()) > 0.99f) {
      sum += d;
      lod += r->lod[c];
      wallDistances.push_back(d);
      ++wall;
      wallSignificant += r->significant[c];
    } else if (p.z() < 0.01 && std::abs(r->normal[c].z()) > 0.99f && p.x() > xmin + 0.5) {
      ++floor;
      floorSignificant += r->significant[c];
    }
  }
  ASSERT_GT(wall, 100u);
  ASSERT_GT(floor, 1000u);
  std::sort(wallDistances.begin(), wallDistances.end());
  const double mean = sum / wall, median = wallDistances[wall / 2];
  std::cout << "M3C2: " << r->measured << " of " << r->cores.size() << " cores measured; wall "
            << wall << " cores, mean " << mean * 100 << " cm, median " << median * 100
            << " cm, mean LoD95 " << lod / wall * 100 << " cm, significant "
            << wallSignificant << "; floor " << floor << " cores, significant "
            << floorSignificant << "\n";
  EXPECT_NEAR(mean, 0.020, 0.002);
  EXPECT_NEAR(median, 0.020, 0.002);
  EXPECT_GT(double(wallSignificant), 0.95 * wall);
  // False significance on the unchanged floor: 5 % at a 95 % level if the spread were known.
  // The cylinders hold ~8 points a cloud (LoD95 0.29 cm at 3 mm noise), so the sample spread
  // is uncertain and the paper's 1.96 lets through more: measured 6.2 % (528 of 8,511) with the
  // sample standard deviation, 7.6 % with the population's. Bound 10 %, 3.8 points above.
  EXPECT_LT(double(floorSignificant), 0.10 * floor);
}

TEST(M3c2, BadSettingsAreInvalid) {
  PointCloud a;
  a.positions = {Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY()};
  compare::M3c2Settings s;
  s.projectionRadius = -0.1;
  EXPECT_FALSE(compare::m3c2(a, a, s).ok());
  EXPECT_FALSE(compare::m3c2(PointCloud{}, a).ok());
  // Three points: no cylinder holds minPoints, every core unmeasured, no crash.
  auto r = compare::m3c2(a, a);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->measured, 0u);
}

}  // namespace
}  // namespace traverse
