// filters::SweepImages on a sweep whose geometry is known exactly: 16 rings 2 deg apart (a
// VLP-16's), 1800 azimuths, every beam ending on a wall 5 m ahead of the sensor (x = 5 in its
// frame) or on nothing (no return behind it). The sensor sits at (10, 20, 1.5) in the map,
// turned by 30 deg, so a lookup that ignored the pose would miss.
#include <gtest/gtest.h>

#include <cmath>

#include "filters/SweepImages.hpp"

namespace traverse::filters {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Sweep {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint16_t> ring;
};

// Ring r at elevation -15 + 2r deg; azimuths at the pixels' centres; the wall x = 5.
Sweep wallSweep() {
  Sweep s;
  for (int r = 0; r < 16; ++r) {
    const double el = (-15.0 + 2.0 * r) * kDeg;
    for (int a = 0; a < 1800; ++a) {
      const double az = -M_PI + (a + 0.5) * 2.0 * M_PI / 1800.0;
      const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
      if (dir.x() < 0.05) continue;  // no return: nothing behind the sensor
      s.points.push_back((dir * (5.0 / dir.x())).cast<float>());
      s.ring.push_back(static_cast<std::uint16_t>(r));
    }
  }
  return s;
}

Eigen::Isometry3f pose() {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translate(Eigen::Vector3f(10.0f, 20.0f, 1.5f));
  T.rotate(Eigen::AngleAxisf(static_cast<float>(30.0 * kDeg), Eigen::Vector3f::UnitZ()));
  return T;
}

// The map point at distance d along (elevation, azimuth) of the sensor frame.
Eigen::Vector3f mapPoint(double elDeg, double azDeg, double d) {
  const double el = elDeg * kDeg, az = azDeg * kDeg;
  const Eigen::Vector3f local =
      (Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)) * d)
          .cast<float>();
  return pose() * local;
}

TEST(SweepImages, APointInFrontOfTheWallIsPassedAndOneBehindItIsNot) {
  const Sweep s = wallSweep();
  SweepImages images(3);
  images.add(1, pose(), s.points, s.ring);
  ASSERT_TRUE(images.has(1));
  EXPECT_FALSE(images.has(0));
  // On ring 8 (+1 deg), 10 deg to the left, 3 m out: the beam there goes on to the wall.
  const double wall = 5.0 / (std::cos(1.0 * kDeg) * std::cos(10.0 * kDeg));
  const auto front = images.beamNear(1, mapPoint(1.0, 10.0, 3.0));
  ASSERT_TRUE(front.has_value());
  EXPECT_NEAR(front->distance, 3.0, 1e-4);
  EXPECT_NEAR(front->range, wall, 0.01);  // the image keeps centimetres
  // Azimuth within a tenth of a 0.2 deg pixel of its centre: under 1 cm off the beam at 3 m.
  EXPECT_LT(front->lateral, 0.01);
  const Eigen::Vector3f expected = (mapPoint(1.0, 10.0, 3.0) - pose().translation()).normalized();
  EXPECT_LT((front->direction - expected).norm(), 1e-5);
  // Behind the wall the beam ends before the point.
  const auto behind = images.beamNear(1, mapPoint(1.0, 10.0, 8.0));
  ASSERT_TRUE(behind.has_value());
  EXPECT_LT(behind->range, behind->distance - 2.0f);
  // Behind the sensor nothing came back: no answer.
  EXPECT_FALSE(images.beamNear(1, mapPoint(1.0, 170.0, 3.0)).has_value());
}

TEST(SweepImages, APointBetweenTwoRingsIsReportedAsFarFromTheBeams) {
  const Sweep s = wallSweep();
  SweepImages images(1);
  images.add(0, pose(), s.points, s.ring);
  // Elevation 0 lies 1 deg from rings 7 and 8: 5.2 cm off either beam at 3 m.
  const auto between = images.beamNear(0, mapPoint(0.0, -20.0, 3.0));
  ASSERT_TRUE(between.has_value());
  EXPECT_NEAR(between->lateral, 3.0 * std::tan(1.0 * kDeg), 0.003);
  // Asked only for beams within 3.5 cm, the lookup answers nothing.
  EXPECT_FALSE(images.beamNear(0, mapPoint(0.0, -20.0, 3.0), 0.035f).has_value());
  // 0.3 deg off ring 8 at 3 m (1.6 cm) is within it.
  const auto near = images.beamNear(0, mapPoint(1.3, -20.0, 3.0), 0.035f);
  ASSERT_TRUE(near.has_value());
  EXPECT_NEAR(near->lateral, 3.0 * 0.3 * kDeg, 0.003);
}

TEST(SweepImages, AMemoryBudgetKeepsEveryKthSweepAndNoRingsKeepNone) {
  const Sweep s = wallSweep();
  // 1000 sweeps x 16 rows x 1800 columns x 4 bytes = 115.2 MB against 10 MiB: every 11th.
  SweepImages images(1000, 1800, 16, std::size_t{10} << 20);
  EXPECT_EQ(images.stride(), 11u);
  images.add(0, pose(), s.points, s.ring);
  images.add(5, pose(), s.points, s.ring);
  images.add(22, pose(), s.points, s.ring);
  EXPECT_TRUE(images.has(0));
  EXPECT_FALSE(images.has(5));
  EXPECT_TRUE(images.has(22));
  EXPECT_FALSE(images.beamNear(5, mapPoint(1.0, 10.0, 3.0)).has_value());
  // Points without rings (a 2-D scanner's sweep) and an index past the end keep nothing.
  images.add(33, pose(), s.points, {});
  EXPECT_FALSE(images.has(33));
  images.add(2000, pose(), s.points, s.ring);
  EXPECT_FALSE(images.has(2000));
}

}  // namespace
}  // namespace traverse::filters
