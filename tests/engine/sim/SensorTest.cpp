// The VLP-16 model, the walk and the IMU against the sensor model and the ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "NearestNeighbour.hpp"
#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

constexpr float kCell = 0.1f;  // [m] voxel of the NN index

// opaqueGlass: panes return every firing (no pass-through, no ghosts), so that a ray that
// hits a surface is exactly a firing that returns.
std::unique_ptr<Session> makeSession(const std::string& name, double duration,
                                     std::uint64_t seed = 7, bool opaqueGlass = true) {
  auto scene = loadScene(name);
  EXPECT_TRUE(scene.ok());
  SimulationSettings settings;
  if (opaqueGlass) {
    settings.lidar.glassReturn = 1.0;
    settings.lidar.glassMirror = 0.0;
  }
  settings.duration = duration;
  settings.seed = seed;
  settings.rig = "backpack-vlp16";  // corridor-37m and lab-13m default to the rover
  settings.cameras.enabled = false;
  settings.reference.spacing = 0.015;
  auto session = Session::create(*scene, settings);
  EXPECT_TRUE(session.ok()) << session.error().message;
  return std::move(session.value());
}

// Points of `sweep` in the world frame: with the pose at each point's firing time, or
// with the single pose at the sweep's start.
std::vector<Eigen::Vector3f> toWorld(const Session& session, const Sweep& sweep, bool perPoint) {
  std::vector<Eigen::Vector3f> out;
  const auto start = session.groundTruth().at(sweep.startTime);
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    const auto pose = perPoint ? session.groundTruth().at(sweep.startTime + sweep.cloud.time[i])
                               : start;
    out.push_back((pose->transform() * sweep.cloud.positions[i].cast<double>()).cast<float>());
  }
  return out;
}

TEST(Vlp16ModelTest, FiringTableFollowsTheDataSheet) {
  EXPECT_EQ(vlp16Elevation(0), -15);
  EXPECT_EQ(vlp16Elevation(1), 1);
  EXPECT_EQ(vlp16Elevation(15), 15);
  EXPECT_EQ(vlp16Ring(0), 0);
  EXPECT_EQ(vlp16Ring(1), 8);
  EXPECT_EQ(vlp16Ring(15), 15);
  Vlp16Settings s;
  EXPECT_NEAR(s.sweepDuration(), 0.0995328, 1e-9);  // 1800 x 55.296 us: ~10 Hz
  const Eigen::Vector3f right = vlp16Direction(1, 3.14159265358979 / 2);  // 90 deg clockwise
  EXPECT_NEAR(right.y(), -std::cos(1.0 * 3.14159265358979 / 180), 1e-6);
}

TEST(Vlp16ModelTest, ClosedRoomReturnsEveryFiring) {
  // lab-13m is closed (doors shut, windows glazed and opaque here): every firing returns.
  auto session = makeSession("lab-13m", 1.5);
  ASSERT_GE(session->sweepCount(), 10u);
  for (std::size_t k : {0ul, 5ul, 12ul}) {
    const auto sweep = session->sweep(k);
    EXPECT_EQ(sweep.rays, 16u * 1800u);
    EXPECT_EQ(sweep.cloud.size(), 16u * 1800u) << "sweep " << k;
  }
}

TEST(Vlp16ModelTest, PointCountIsFiringsMinusNoReturns) {
  // corridor-37m has open spaces to a courtyard: abreast of the first one (x 9..12 m, ~8 s
  // into the walk) many rays leave the building. Count the rays that find no surface
  // independently, by casting the sensor model's rays noise-free from the true poses.
  auto session = makeSession("corridor-37m", 9.0);
  const auto& s = session->settings().lidar;
  const auto sweep = session->sweep(80);
  std::size_t hits = 0;
  for (int seq = 0; seq < s.firingsPerSweep; ++seq) {
    for (int ch = 0; ch < 16; ++ch) {
      const double dt = seq * s.firingCycle + ch * s.channelSpacing;
      const auto T = session->groundTruth().at(sweep.startTime + dt)->transform();
      const double az = dt * (s.azimuthStepDeg / s.firingCycle) * 3.14159265358979 / 180;
      Ray ray{T.translation().cast<float>(),
              (T.linear() * vlp16Direction(ch, az).cast<double>()).cast<float>(),
              static_cast<float>(s.maxRange), static_cast<float>(s.minRange)};
      hits += session->caster().cast(ray).hit() ? 1 : 0;
    }
  }
  EXPECT_LT(hits, 16u * 1800u - 500u);  // rays leave through the open spaces
  EXPECT_GT(hits, 16u * 1800u / 2);
  // The simulator's rays are float and these are recomputed in double with another pi, so
  // they differ by ~1e-7 rad: a ray grazing an opening's edge could then hit in one and miss
  // in the other (and which one may change with the compiler or Embree's kernels). Measured
  // on this sweep: 24408 hits both ways; turning every ray by 1e-5 or 1e-4 rad still gives
  // 24408, 1e-3 rad gives 24403-24405. So a flip is a rare edge case and 3 rays (0.01 % of
  // the firings) of tolerance leave a wide margin, while a lost or invented point per
  // no-return (hundreds here) still fails.
  EXPECT_NEAR(static_cast<double>(sweep.cloud.size()), static_cast<double>(hits), 3.0);
  EXPECT_EQ(sweep.rays, 16u * 1800u);
}

TEST(Vlp16ModelTest, PointsCarryRingAndFiringTime) {
  auto session = makeSession("lab-13m", 1.0);
  const auto sweep = session->sweep(3);
  const auto& s = session->settings().lidar;
  ASSERT_TRUE(sweep.cloud.has(kRing) && sweep.cloud.has(kTime) && sweep.cloud.has(kIntensity));
  std::map<std::uint16_t, std::size_t> perRing;
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    ++perRing[sweep.cloud.ring[i]];
    const int seq = static_cast<int>(i / 16), ch = static_cast<int>(i % 16);
    EXPECT_NEAR(sweep.cloud.time[i], seq * s.firingCycle + ch * s.channelSpacing, 1e-7);
    EXPECT_EQ(sweep.cloud.ring[i], vlp16Ring(ch));
    if (i > 0) {
      EXPECT_GE(sweep.cloud.time[i], sweep.cloud.time[i - 1]);
    }
  }
  EXPECT_EQ(perRing.size(), 16u);
  for (const auto& [ring, n] : perRing) EXPECT_EQ(n, 1800u) << "ring " << ring;
  EXPECT_NEAR(sweep.startTime, session->settings().startTime + 3 * s.sweepDuration(), 1e-9);
}

// One 3 s walk in corridor-55m and its reference, shared by the geometric tests.
class CorridorWalkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    session_ = makeSession("corridor-55m", 3.0).release();
    auto reference = session_->referenceCloud();
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    reference_ = new PointCloud(std::move(reference.value()));
    index_ = new test::VoxelIndex(reference_->positions, kCell);
  }
  static void TearDownTestSuite() {
    delete index_;
    delete reference_;
    delete session_;
  }
  static Session* session_;
  static PointCloud* reference_;
  static test::VoxelIndex* index_;
};

Session* CorridorWalkTest::session_ = nullptr;
PointCloud* CorridorWalkTest::reference_ = nullptr;
test::VoxelIndex* CorridorWalkTest::index_ = nullptr;

TEST_F(CorridorWalkTest, SweepLiesOnTheReferenceWithinTheNoise) {
  ASSERT_NE(index_, nullptr);
  for (std::size_t k : {4ul, 22ul}) {
    const auto sweep = session_->sweep(k);
    const auto stats = test::nnStats(*index_, toWorld(*session_, sweep, true), kCell);
    std::cout << "[ figures  ] sweep " << k << ": " << sweep.cloud.size() << " points, NN mean "
              << stats.mean << " m, median " << stats.median << " m\n";
    EXPECT_LE(stats.mean, 0.02) << "sweep " << k;
    EXPECT_LT(stats.farFraction, 0.002) << "sweep " << k;
    // Noise sigma 1.5 cm: the median distance is not tiny either (the noise is there).
    EXPECT_GT(stats.median, 0.004) << "sweep " << k;
  }
}

TEST_F(CorridorWalkTest, MotionDistortsTheSweep) {
  // At walking speed the sensor moves ~12 cm during a sweep: one pose per sweep smears the
  // points off the surfaces; the per-point poses put them back.
  ASSERT_NE(index_, nullptr);
  const auto sweep = session_->sweep(24);
  const auto deskewed = test::nnStats(*index_, toWorld(*session_, sweep, true), kCell);
  const auto raw = test::nnStats(*index_, toWorld(*session_, sweep, false), kCell);
  std::cout << "[ figures  ] NN mean with per-point poses " << deskewed.mean
            << " m, with the sweep-start pose " << raw.mean << " m\n";
  // Measured (Embree's best and SSE2 kernels alike): 0.0307 m with the sweep-start pose,
  // 0.0116 m with per-point poses, 2.65x. The claim is the ratio (bound 2x); the absolute
  // bound, 2.5 cm, only says the smear is centimetres and leaves ~20 % below the figure.
  EXPECT_GT(raw.mean, 2.0 * deskewed.mean) << raw.mean << " vs " << deskewed.mean;
  EXPECT_GT(raw.mean, 0.025);
}

TEST_F(CorridorWalkTest, ReferenceHoldsOnlyVisibleSurfaces) {
  // Faces the walk never sees (the slabs' outer sides, wall faces inside other boxes) are
  // not sampled: nothing below the floor top or above the ceiling underside.
  ASSERT_NE(reference_, nullptr);
  const auto b = reference_->bounds();
  EXPECT_GT(b.min.z(), -0.001);
  EXPECT_LT(b.max.z(), 3.001);
  EXPECT_GT(reference_->size(), 500000u);
}

TEST(Vlp16ModelTest, GlassPassesMirrorsAndReturns) {
  // Walking along hall-glass's south glass wall (y = 0, outside is y < -0.1): some firings
  // return from the pane, some pass through and find nothing (the hall's outside is empty),
  // and mirrored ones come back as ghosts behind the glass, as seed 000 describes.
  auto session = makeSession("hall-glass", 12.0, 7, false);
  std::size_t ghosts = 0, onPane = 0, points = 0, rays = 0;
  for (std::size_t k = 70; k < 110; k += 10) {
    const auto sweep = session->sweep(k);
    rays += sweep.rays;
    points += sweep.cloud.size();
    const auto world = toWorld(*session, sweep, true);
    for (const auto& p : world) {
      if (p.y() < -0.3f) ++ghosts;
      if (std::abs(p.y() + 0.05f) < 0.1f && p.z() > 0.2f && p.z() < 3.3f) ++onPane;
    }
  }
  EXPECT_GT(ghosts, 500u);
  EXPECT_GT(onPane, 200u);
  EXPECT_LT(points, rays - 1000u);  // pass-through firings that found nothing
  // Glass that always answers gives no ghosts.
  auto opaque = makeSession("hall-glass", 12.0, 7, true);
  std::size_t opaqueGhosts = 0;
  const auto sweep = opaque->sweep(80);
  for (const auto& p : toWorld(*opaque, sweep, true)) opaqueGhosts += p.y() < -0.3f ? 1 : 0;
  EXPECT_EQ(opaqueGhosts, 0u);
}

TEST(WalkTest, OperatorWalksLikeAPerson) {
  auto session = makeSession("corridor-55m", 0.0);
  const auto& walk = session->walk();
  EXPECT_GE(walk.speed, 1.0);
  EXPECT_LE(walk.speed, 1.4);
  const auto& poses = session->groundTruth().poses();
  double zMin = 1e9, zMax = -1e9, vMax = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Vector3d d = poses[i].translation - poses[i - 1].translation;
    const double dt = poses[i].time - poses[i - 1].time;
    vMax = std::max(vMax, d.head<2>().norm() / dt);
    if (poses[i].time - poses.front().time > 2.0) {
      zMin = std::min(zMin, poses[i].translation.z());
      zMax = std::max(zMax, poses[i].translation.z());
    }
  }
  EXPECT_NEAR((zMax - zMin) / 2, 0.025, 0.005);  // gait bounce
  EXPECT_NEAR((zMax + zMin) / 2, 2.0, 0.01);      // backpack height
  EXPECT_LT(vMax, 1.5);
  // The walk ends at the path's end, where it started to brake.
  const auto& end = session->scene().path.back();
  EXPECT_LT((poses.back().translation.head<2>() - end).norm(), 0.05);
  EXPECT_NEAR(session->groundTruth().pathLength(), 80.0, 15.0);
}

TEST(ImuTest, ReadsGravityAndTheTurns) {
  auto session = makeSession("corridor-55m", 12.0);
  const auto imu = simulateImu(session->groundTruth(), session->settings().imu, 3, "velodyne");
  ASSERT_NEAR(static_cast<double>(imu.size()), 12.0 * 200, 5);
  Eigen::Vector3d meanForce = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  for (const auto& m : imu) {
    meanForce += Eigen::Vector3d(m.linearAcceleration.x, m.linearAcceleration.y,
                                 m.linearAcceleration.z);
    yaw += m.angularVelocity.z / 200.0;
  }
  meanForce /= static_cast<double>(imu.size());
  EXPECT_NEAR(meanForce.z(), 9.81, 0.15);
  // The integrated gyro follows the true heading change to within bias and noise.
  const auto& a = session->groundTruth().poses().front().rotation;
  const auto& b = session->groundTruth().poses().back().rotation;
  const double trueYaw = std::atan2(
      (a.conjugate() * b).toRotationMatrix()(1, 0), (a.conjugate() * b).toRotationMatrix()(0, 0));
  EXPECT_NEAR(yaw, trueYaw, 0.2);
  EXPECT_LT(imu.front().orientationCovariance[0], 0.0);  // no orientation, as ROS says
}

}  // namespace
}  // namespace traverse::sim
