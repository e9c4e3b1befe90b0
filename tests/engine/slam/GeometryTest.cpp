// The building blocks: rigid alignment, deskew, voxel map, ICP on a synthetic room.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "slam/Evaluation.hpp"
#include "slam/Features.hpp"
#include "slam/Icp.hpp"
#include "slam/ImuTrack.hpp"
#include "slam/VoxelMap.hpp"

namespace traverse::slam {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yawDeg, double rollDeg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yawDeg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rollDeg * M_PI / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Points on the six faces of a 10 x 6 x 3 m box with a 1 m pillar, with 5 mm noise.
SweepPoints room(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> noise(0, 0.005f);
  SweepPoints s;
  for (int i = 0; i < n; ++i) {
    const float a = u(rng), b = u(rng);
    Eigen::Vector3f p;
    switch (i % 7) {
      case 0: p = {-5 + 10 * a, -3 + 6 * b, 0}; break;
      case 1: p = {-5 + 10 * a, -3 + 6 * b, 3}; break;
      case 2: p = {-5, -3 + 6 * a, 3 * b}; break;
      case 3: p = {5, -3 + 6 * a, 3 * b}; break;
      case 4: p = {-5 + 10 * a, -3, 3 * b}; break;
      case 5: p = {-5 + 10 * a, 3, 3 * b}; break;
      default: p = {2.0f + (a < 0.5f ? 0.0f : 1.0f), 1 + b, 3 * u(rng)}; break;
    }
    p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    s.points.push_back(p);
  }
  return s;
}

TEST(Alignment, RecoversAKnownRigidMotion) {
  const auto T = pose(3, -2, 0.5, 37, 5);
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 50; ++i) {
    a.emplace_back(std::sin(i * 0.3) * 10, i * 0.5, std::cos(i * 0.7));
    b.push_back(T * a.back());
  }
  auto r = alignRigid(a, b);
  ASSERT_TRUE(r.ok());
  EXPECT_LT((r->matrix() - T.matrix()).norm(), 1e-9);
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_FALSE(alignRigid(line, line).ok());
  EXPECT_FALSE(alignRigid({}, {}).ok());
}

TEST(Alignment, AteIsZeroForAMovedCopyAndSeesAnError) {
  Trajectory truth, moved, bent;
  const auto T = pose(10, 5, 1, 90);
  for (int i = 0; i <= 100; ++i) {
    const auto p = pose(0.1 * i, std::sin(0.05 * i), 0, 3 * i);
    truth.add(StampedPose::fromTransform(i * 0.1, p));
    moved.add(StampedPose::fromTransform(i * 0.1, T * p));
    bent.add(StampedPose::fromTransform(i * 0.1, pose(0.1 * i, std::sin(0.05 * i) +
                                                     (i > 50 ? 0.2 : 0.0), 0, 0)));
  }
  auto a = absoluteTrajectoryError(moved, truth);
  ASSERT_TRUE(a.ok());
  EXPECT_LT(a->rmse, 1e-9);
  EXPECT_EQ(a->pairs, 101u);
  auto b = absoluteTrajectoryError(bent, truth);
  ASSERT_TRUE(b.ok());
  EXPECT_GT(b->rmse, 0.05);
  EXPECT_LT(b->rmse, 0.15);
}

TEST(Deskew, TurnsTheReportedCircleIntoTheSweptSpiral) {
  // A sensor moving 1 m along x during the sweep sees a wall point at the sweep's end
  // displaced by 1 m; deskew moves it back into the start frame.
  SweepPoints s;
  s.points = {{5, 0, 0}, {4, 0, 0}};
  s.time = {0.0f, 0.1f};
  const auto motion = pose(1, 0, 0, 0);
  const auto d = deskew(s, motion, 0.1);
  EXPECT_NEAR(d.points[0].x(), 5, 1e-6);
  EXPECT_NEAR(d.points[1].x(), 5, 1e-6);
  const auto half = interpolateMotion(pose(0, 0, 0, 90), 0.5);
  EXPECT_NEAR(Eigen::AngleAxisd(half.linear()).angle(), M_PI / 4, 1e-9);
}

TEST(VoxelMap, NearestFindsTheClosestPointWithinTheGate) {
  VoxelMap map(0.5, 20);
  SweepPoints s;
  s.points = {{0.1f, 0.1f, 0.1f}, {1, 0, 0}, {1.2f, 0.1f, 0}};
  map.insert(s, pose(0, 0, 0, 0));
  EXPECT_EQ(map.size(), 3u);
  auto hit = map.nearest({1.15f, 0.1f, 0}, 0.5f);
  ASSERT_TRUE(hit.found);
  EXPECT_NEAR(hit.point.x(), 1.2f, 1e-6);
  EXPECT_TRUE(hit.normal.isZero());  // 2 points are no plane
  EXPECT_FALSE(map.nearest({3, 3, 3}, 0.5f).found);
  // A flat patch in one voxel (a wall at y = 2.2) gets its plane normal.
  SweepPoints wall;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) wall.points.push_back({2.05f + 0.04f * i, 2.2f, 0.05f + 0.04f * j});
  map.insert(wall, pose(0, 0, 0, 0));
  hit = map.nearest({2.2f, 2.3f, 0.2f}, 0.5f);
  ASSERT_TRUE(hit.found);
  EXPECT_NEAR(std::abs(hit.normal.y()), 1.0f, 1e-4);
  // Kept points stay voxel/sqrt(20) = 11 cm apart: a 4 x 4 grid of the 4 cm patch.
  EXPECT_EQ(map.size(), 3u + 16u);
  map.removeFar(Eigen::Vector3d(0, 0, 0), 0.6);
  EXPECT_EQ(map.size(), 1u);
}

// A map used as an exact index (a million points allowed per voxel, more than a cell's block
// holds) and a SLAM map (20 per voxel) answer as a brute-force search over what they kept, also
// after far cells were dropped (the last cell then takes a dropped one's place).
TEST(VoxelMap, NearestIsTheBruteForceNearestOfTheKeptPointsAtAnyPointsPerVoxel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  SweepPoints cloud;
  for (int i = 0; i < 20000; ++i) cloud.points.push_back({u(rng), u(rng), 0.3f * u(rng)});
  for (const int perVoxel : {20, 1000000}) {
    VoxelMap map(0.5, perVoxel);
    map.insert(cloud, Eigen::Isometry3d::Identity());
    if (perVoxel > 20) {
      EXPECT_EQ(map.size(), cloud.size());  // nothing closer than 0.5 mm: every point kept
    }
    map.removeFar(Eigen::Vector3d(1.0, 0.0, 0.0), 2.5);
    // The kept points: the map's answer to each cloud point at zero distance.
    std::vector<Eigen::Vector3f> kept;
    for (const auto& p : cloud.points) {
      const auto hit = map.nearest(p, 1e-6f);
      if (hit.found) kept.push_back(p);
    }
    EXPECT_EQ(kept.size(), map.size());
    // Radii below a voxel, of one (the SLAM's), and beyond the 3.5 voxels the pruned search
    // handles (the search of the whole box).
    for (int k = 0; k < 4000; ++k) {
      const float radius = std::array<float, 4>{0.3f, 0.5f, 1.1f, 2.0f}[k % 4];
      const Eigen::Vector3f q(u(rng), u(rng), 0.3f * u(rng));
      float best = radius * radius;
      const Eigen::Vector3f* want = nullptr;
      for (const auto& p : kept) {
        const float d2 = (p - q).squaredNorm();
        if (d2 < best) {
          best = d2;
          want = &p;
        }
      }
      const auto hit = map.nearest(q, radius);
      ASSERT_EQ(hit.found, want != nullptr);
      if (want) {
        ASSERT_EQ(hit.point, *want);
      }
    }
  }
}

TEST(Icp, PointToPlaneRecoversASmallMotionInARoom) {
  const auto target = room(20000, 1);
  SweepPoints withNormals = target;
  withNormals.normals = estimateNormals(target.points, target.points, 0.6, 10);
  std::size_t planar = 0;
  for (const auto& n : withNormals.normals) planar += !n.isZero();
  EXPECT_GT(planar, target.size() * 6 / 10);  // faces are planes, edges and corners are not
  VoxelMap map(0.5, 20);
  map.insert(withNormals, Eigen::Isometry3d::Identity());
  const auto truth = pose(0.3, -0.2, 0.05, 6);
  SweepPoints source = room(4000, 2);
  for (auto& p : source.points) p = (truth.inverse().cast<float>() * p).eval();
  IcpSettings settings;
  settings.maxCorrespondence = 1.0;
  settings.maxIterations = 40;
  const auto r = registerToMap(source, map, Eigen::Isometry3d::Identity(), settings);
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(r.pose.linear().transpose() * truth.linear()).angle(), 0.002);
  EXPECT_GT(r.fitness, 0.95);
  EXPECT_LT(r.rmse, 0.02);
  EXPECT_GT(r.constraint, 0.05);  // six faces constrain every direction
}

TEST(Icp, AFeaturelessCorridorIsReportedAsDegenerate) {
  // Floor, ceiling and two walls along x: nothing fixes the position along x.
  SweepPoints s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 8000; ++i) {
    const float x = -20 + 40 * u(rng), a = u(rng);
    switch (i % 4) {
      case 0: s.points.push_back({x, -1 + 2 * a, 0}); break;
      case 1: s.points.push_back({x, -1 + 2 * a, 3}); break;
      case 2: s.points.push_back({x, -1, 3 * a}); break;
      default: s.points.push_back({x, 1, 3 * a}); break;
    }
  }
  s.normals = estimateNormals(s.points, s.points, 0.6, 10);
  VoxelMap map(0.5, 20);
  map.insert(s, Eigen::Isometry3d::Identity());
  const auto r = registerToMap(s, map, pose(0.05, 0, 0, 0), IcpSettings{});
  EXPECT_LT(r.constraint, 0.01);

  // With the degenerate axis held, the guess's 0.3 m along x stays and y, z are solved.
  IcpSettings held;
  held.minConstraint = 0.005;
  const auto h = registerToMap(s, map, pose(0.3, 0.05, 0.04, 0), held);
  EXPECT_EQ(h.degenerateAxes, 1);
  EXPECT_GT(std::abs(h.weakAxis.x()), 0.99);
  EXPECT_NEAR(h.pose.translation().x(), 0.3, 1e-3);
  EXPECT_NEAR(h.pose.translation().y(), 0.0, 0.005);
  EXPECT_NEAR(h.pose.translation().z(), 0.0, 0.005);
}

TEST(ImuTrack, GyroIntegratesToTheRotationTurned) {
  // 200 Hz, 1 rad/s about z for 0.5 s, then 2 rad/s about x: rotations compose in the body.
  std::vector<ImuSample> samples;
  for (int i = 0; i <= 200; ++i) {
    ImuSample s;
    s.time = 100.0 + i * 0.005;
    s.gyro = s.time < 100.5 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(2, 0, 0);
    samples.push_back(s);
  }
  std::swap(samples[3], samples[50]);  // any order in
  const ImuTrack imu(samples);
  EXPECT_TRUE(imu.covers(100.1, 100.9));
  EXPECT_FALSE(imu.covers(99.0, 100.2));
  const auto yaw = imu.rotation(100.0, 100.5);
  EXPECT_NEAR(Eigen::AngleAxisd(yaw).angle(), 0.5, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(yaw).axis().z(), 1.0, 1e-9);
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  EXPECT_LT(imu.rotation(100.25, 100.75).angularDistance(expected), 1e-9);
  // A mounting rotation turns the rates into the sensor frame.
  const ImuTrack mounted(samples, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2,
                                                                        Eigen::Vector3d::UnitY())));
  EXPECT_NEAR(Eigen::AngleAxisd(mounted.rotation(100.0, 100.5)).axis().x(), 1.0, 1e-9);
}

}  // namespace
}  // namespace traverse::slam
