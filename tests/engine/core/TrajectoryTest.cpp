#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "TestData.hpp"
#include "core/Trajectory.hpp"

namespace traverse {
namespace {

// A walk around a 10 m x 4 m rectangle at 1.2 m/s, turning at the corners, sampled at 10 Hz.
Trajectory rectangleWalk() {
  Trajectory t;
  const double speed = 1.2, dt = 0.1;
  const Eigen::Vector2d corners[] = {{0, 0}, {10, 0}, {10, 4}, {0, 4}, {0, 0}};
  double time = 100.0;
  for (int leg = 0; leg < 4; ++leg) {
    const Eigen::Vector2d a = corners[leg], b = corners[leg + 1];
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int steps = static_cast<int>(std::round((b - a).norm() / (speed * dt)));
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
      StampedPose pose;
      pose.time = time;
      pose.translation = {p.x(), p.y(), 1.5 + 0.02 * std::sin(time * 6.0)};
      pose.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
      t.add(pose);
      time += dt;
    }
  }
  return t;
}

TEST(Trajectory, InterpolatesTranslationLinearlyAndRotationBySlerp) {
  Trajectory t;
  StampedPose a, b;
  a.time = 1.0;
  b.time = 3.0;
  b.translation = {2, 4, 6};
  b.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  t.add(b);
  t.add(a);  // out of order: kept sorted
  EXPECT_DOUBLE_EQ(t.startTime(), 1.0);
  auto mid = t.at(2.0);
  ASSERT_TRUE(mid.ok());
  EXPECT_TRUE(mid->translation.isApprox(Eigen::Vector3d(1, 2, 3)));
  const double yaw = Eigen::AngleAxisd(mid->rotation).angle();
  EXPECT_NEAR(yaw, M_PI / 4, 1e-12);
  EXPECT_FALSE(t.at(0.5).ok());
  EXPECT_FALSE(t.at(3.5).ok());
}

TEST(Trajectory, TumRoundTripKeepsEveryPose) {
  const Trajectory walk = rectangleWalk();
  EXPECT_NEAR(walk.pathLength(), 28.0 - 1.2 * 0.1, 0.2);
  const std::string path = test::scratchDir() + "/walk.tum";
  ASSERT_TRUE(writeTum(path, walk).ok());
  auto back = readTum(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), walk.size());
  for (std::size_t i = 0; i < walk.size(); ++i) {
    EXPECT_NEAR((*back)[i].time, walk[i].time, 1e-9);
    EXPECT_LT(((*back)[i].translation - walk[i].translation).norm(), 2e-6);
    EXPECT_LT((*back)[i].rotation.angularDistance(walk[i].rotation), 1e-8);
  }
}

TEST(Trajectory, KittiRoundTripWithTimes) {
  const Trajectory walk = rectangleWalk();
  const std::string dir = test::scratchDir();
  ASSERT_TRUE(writeKitti(dir + "/poses.txt", walk, dir + "/times.txt").ok());
  auto back = readKitti(dir + "/poses.txt", dir + "/times.txt");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), walk.size());
  for (std::size_t i = 0; i < walk.size(); i += 17) {
    EXPECT_NEAR((*back)[i].time, walk[i].time, 1e-9);
    EXPECT_TRUE((*back)[i].transform().isApprox(walk[i].transform(), 1e-8));
  }
  auto noTimes = readKitti(dir + "/poses.txt", {}, 0.1);
  ASSERT_TRUE(noTimes.ok());
  EXPECT_NEAR((*noTimes)[10].time, 1.0, 1e-12);
}

TEST(Trajectory, BadFilesGiveALineNumberedError) {
  const std::string dir = test::scratchDir();
  std::ofstream(dir + "/bad.tum") << "# comment\n1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n";
  auto r = readTum(dir + "/bad.tum");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("bad.tum:3"), std::string::npos) << r.error().message;
  std::ofstream(dir + "/q.tum") << "1.0 0 0 0 0 0 0 2\n";
  EXPECT_FALSE(readTum(dir + "/q.tum").ok());
  auto missing = readTum(dir + "/none.tum");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
}

}  // namespace
}  // namespace traverse
