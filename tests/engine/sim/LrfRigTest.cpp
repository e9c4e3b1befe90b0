// Seed 002's three-LRF robot (hokuyo-3) on seminar-epochs and seed 001's stop-and-go
// pan-tilt scanner (static-pantilt) on flat-4-rooms: beam and point counts per scan, ranges
// against a noise-free cast, extrinsics, odometry packets, and the bags in python3-rosbag.
#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "TestData.hpp"
#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<Session> makeSession(const std::string& scene, SimulationSettings settings) {
  auto loaded = loadScene(scene);
  EXPECT_TRUE(loaded.ok());
  auto session = Session::create(*loaded, settings);
  EXPECT_TRUE(session.ok()) << session.error().message;
  return session.ok() ? std::move(session.value()) : nullptr;
}

std::string run(const std::string& command) { return traverse::test::commandOutput(command); }

std::string scratch(const std::string& name) {
  const auto dir = traverse::test::processScratchDir(name);
  std::filesystem::remove_all(dir);
  return dir;
}

// The world point of beam `b` of `scan` taken by `mount`, from the true per-beam pose.
Eigen::Vector3d beamPoint(const Session& s, const LrfMount& mount, const msg::LaserScan& scan,
                          std::size_t b) {
  const double a = scan.angleMin + b * scan.angleIncrement;
  const Eigen::Vector3d local(scan.ranges[b] * std::cos(a), scan.ranges[b] * std::sin(a), 0);
  const auto pose = s.groundTruth().at(scan.header.stamp.toSec() + b * scan.timeIncrement);
  return pose->transform() * mount.baseFromScanner * local;
}

TEST(HokuyoTest, SeminarEpochsDefaultsToThreeUtm30lxWith1081BeamsAt40Hz) {
  SimulationSettings settings;
  settings.duration = 2.0;
  auto session = makeSession("seminar-epochs", settings);
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(session->rig(), "hokuyo-3");
  EXPECT_GE(session->walk().speed, 0.2);
  EXPECT_LE(session->walk().speed, 0.4);
  ASSERT_EQ(session->lrfs().size(), 3u);
  const char* topics[] = {"/scan_front", "/scan_left", "/scan_right"};
  double sum2Near = 0, sum2Far = 0;
  int nNear = 0, nFar = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& lrf = *session->lrfs()[i];
    EXPECT_EQ(lrf.mount().topic, topics[i]);
    EXPECT_EQ(lrf.scanCount(), 80u);  // 2 s at 40 Hz
    for (std::size_t k = 5; k < 80; k += 25) {
      const auto scan = lrf.scan(k);
      ASSERT_EQ(scan.ranges.size(), 1081u);
      EXPECT_NEAR(scan.angleMin, -135.0 * kPi / 180, 1e-6);
      EXPECT_NEAR(scan.angleMax, 135.0 * kPi / 180, 1e-6);
      EXPECT_NEAR(scan.angleIncrement, 0.25 * kPi / 180, 1e-7);
      EXPECT_NEAR(scan.scanTime, 0.025, 1e-9);
      EXPECT_NEAR(scan.timeIncrement, 0.025 / 1440, 1e-10);
      EXPECT_FLOAT_EQ(scan.rangeMax, 30.0f);
      int finite = 0;
      for (int b = 0; b < 1081; ++b) {
        if (!std::isfinite(scan.ranges[b])) continue;
        ++finite;
        const float truth = lrf.trueRange(k, b);
        ASSERT_TRUE(std::isfinite(truth)) << b;
        EXPECT_GE(scan.ranges[b], 0.1f);
        EXPECT_LE(scan.ranges[b], 30.0f);
        const double e = scan.ranges[b] - truth;
        EXPECT_LT(std::abs(e), truth <= 10 ? 0.06 : 0.16) << b;
        if (truth < 9.5) {
          sum2Near += e * e;
          ++nNear;
        } else if (truth > 10.5) {
          sum2Far += e * e;
          ++nFar;
        }
      }
      EXPECT_GT(finite, 1000) << topics[i];  // indoors, the windows let a few beams out
    }
  }
  const double sigma = std::sqrt(sum2Near / nNear);
  EXPECT_GT(sigma, 0.008);  // ~1 cm up to 10 m
  EXPECT_LT(sigma, 0.012);
  // Down the 20 m corridor the front scanner sees beyond 10 m: ~3 cm there.
  ASSERT_GT(nFar, 30);
  const double far = std::sqrt(sum2Far / nFar);
  EXPECT_GT(far, 0.024);
  EXPECT_LT(far, 0.036);
}

TEST(ConstructionSiteTest, TheRoversScansSeeTheClutterBeforeTheWalls) {
  SimulationSettings settings;  // construction-site defaults to seed 003's rover
  settings.duration = 3.0;
  auto session = makeSession("construction-site", settings);
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(session->rig(), "rover-2d");
  const auto* h = session->horizontalScanner();
  ASSERT_NE(h, nullptr);
  const auto scan = h->scan(10, "laser_horizontal");
  int finite = 0, inside = 0;
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    if (!std::isfinite(scan.ranges[b])) continue;
    ++finite;
    const double a = scan.angleMin + b * scan.angleIncrement;
    const auto pose = session->groundTruth().at(scan.header.stamp.toSec() + b * scan.timeIncrement);
    const Eigen::Vector3d w = pose->transform() * Eigen::Vector3d(scan.ranges[b] * std::cos(a),
                                                                  scan.ranges[b] * std::sin(a), 0);
    // Not on the 18 x 12 m envelope: a column, a stack, the scaffold or the unfinished wall.
    inside += w.x() > 0.15 && w.x() < 17.85 && w.y() > 0.15 && w.y() < 11.85;
  }
  EXPECT_GT(finite, 200);
  EXPECT_GT(inside, finite / 5);  // cluttered: a fifth of the beams stop short of the walls
}

TEST(HokuyoTest, ExtrinsicsPutTheScanPlanesWhereRigJsonSays) {
  SimulationSettings settings;
  settings.duration = 1.0;
  auto session = makeSession("seminar-epochs", settings);
  ASSERT_NE(session, nullptr);
  const auto mounts = hokuyoMounts();
  // front: level at 0.40 m; left/right: vertical planes through their mounts, reaching the
  // ceiling (3.0 m) and the floor.
  const auto& front = *session->lrfs()[0];
  const auto scan = front.scan(10);
  for (std::size_t b = 0; b < scan.ranges.size(); b += 7) {
    if (!std::isfinite(scan.ranges[b])) continue;
    EXPECT_NEAR(beamPoint(*session, mounts[0], scan, b).z(), 0.40, 0.02) << b;
  }
  for (std::size_t i = 1; i < 3; ++i) {
    const auto& lrf = *session->lrfs()[i];
    const auto v = lrf.scan(10);
    double minZ = 10, maxZ = -10;
    for (std::size_t b = 0; b < v.ranges.size(); ++b) {
      if (!std::isfinite(v.ranges[b])) continue;
      const Eigen::Vector3d inBase =
          mounts[i].baseFromScanner *
          Eigen::Vector3d(v.ranges[b] * std::cos(v.angleMin + b * v.angleIncrement),
                          v.ranges[b] * std::sin(v.angleMin + b * v.angleIncrement), 0);
      // In the base frame the plane is vertical and yawed +-30 deg from the cross-section.
      const Eigen::Vector3d normal(-std::cos(kPi / 6),
                                   i == 1 ? -std::sin(kPi / 6) : std::sin(kPi / 6), 0);
      EXPECT_NEAR((inBase - mounts[i].baseFromScanner.translation()).dot(normal), 0.0, 1e-4);
      const double z = beamPoint(*session, mounts[i], v, b).z();
      minZ = std::min(minZ, z);
      maxZ = std::max(maxZ, z);
    }
    EXPECT_LT(minZ, 0.05) << i;  // floor
    EXPECT_GT(maxZ, 2.95) << i;  // ceiling
    EXPECT_LT(maxZ, 3.06) << i;
  }
}

TEST(HokuyoTest, EpochTwoScansSeeTheAddedChairs) {
  // The left scanner sweeps the corridor's north side where epoch 2 put three chairs.
  SimulationSettings settings;
  settings.duration = 14.0;
  settings.seed = 4;
  auto one = makeSession("seminar-epochs", settings);
  settings.epoch = 2;
  auto two = makeSession("seminar-epochs", settings);
  ASSERT_NE(one, nullptr);
  ASSERT_NE(two, nullptr);
  const auto mounts = hokuyoMounts();
  auto chairHits = [&](const Session& s) {
    int n = 0;
    const auto& lrf = *s.lrfs()[1];
    for (std::size_t k = 0; k < lrf.scanCount(); k += 4) {
      const auto scan = lrf.scan(k);
      for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
        if (!std::isfinite(scan.ranges[b])) continue;
        const auto p = beamPoint(s, mounts[1], scan, b);
        n += p.x() > 2.95 && p.x() < 5.5 && p.y() > 9.35 && p.y() < 9.9 && p.z() > 0.05 &&
             p.z() < 0.95;
      }
    }
    return n;
  };
  EXPECT_EQ(chairHits(*one), 0);
  EXPECT_GT(chairHits(*two), 100);
}

TEST(PanTiltTest, FlatDefaultsToStopAndGoWithTheSeedsRasterAndTiming) {
  SimulationSettings settings;  // 1 deg: the seed's 181 x 91 raster at 50 points/s
  settings.duration = 400.0;
  auto session = makeSession("flat-4-rooms", settings);
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(session->rig(), "static-pantilt");
  EXPECT_EQ(settings.pantilt.pointsPerStation(), 181u * 91u);
  EXPECT_NEAR(settings.pantilt.scanTime(), 16471 / 50.0, 1e-9);
  const auto& plan = session->stopAndGo();
  ASSERT_EQ(plan.stations.size(), 1u);  // 2 s settle + 329.4 s + 2 s, the next is too far
  // Standing still while scanning: the pose does not change across the station.
  const auto& st = plan.stations[0];
  const auto a = session->groundTruth().at(st.start), b = session->groundTruth().at(st.end);
  EXPECT_LT((a->translation - b->translation).norm(), 1e-9);
  EXPECT_NEAR(a->translation.z(), 0.40, 1e-9);
  EXPECT_NEAR((a->translation.head<2>() - session->scene().path[0]).norm(), 0.0, 1e-9);
}

class PanTiltSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimulationSettings settings;
    settings.pantilt.stepDeg = 5.0;  // 37 x 19 = 703 points, 14.06 s per station
    settings.seed = 6;
    settings.writeReference = false;
    session_ = makeSession("flat-4-rooms", settings).release();
  }
  static void TearDownTestSuite() { delete session_; }
  static Session* session_;
};
Session* PanTiltSession::session_ = nullptr;

TEST_F(PanTiltSession, EveryStationIsOneRasterOfThresholdedPointsOnTheWalls) {
  ASSERT_NE(session_, nullptr);
  const auto& plan = session_->stopAndGo();
  ASSERT_EQ(plan.stations.size(), 11u);  // hall, C, C, D, D, hall, A, A, hall, B, B
  EXPECT_EQ(session_->settings().pantilt.pointsPerStation(), 37u * 19u);
  for (const auto& st : plan.stations) {
    EXPECT_NEAR(st.end - st.start, 703 / 50.0, 1e-6);
    const auto scan = session_->panTilt()->scan(st);
    EXPECT_EQ(scan.rays, 703u);
    EXPECT_GT(scan.cloud.size(), 640u);  // closed rooms: all but the window beams return
    EXPECT_LE(scan.cloud.size(), 703u);
    ASSERT_EQ(scan.cloud.intensity.size(), scan.cloud.size());
    for (const auto& p : scan.cloud.positions) {
      EXPECT_GE(p.norm(), 0.025f);
      EXPECT_LE(p.norm(), 30.0f);
      // Tilt 0..90 deg: nothing below the scanner's level; pan +-90: nothing behind.
      EXPECT_GT(p.z(), -0.12f);
      EXPECT_GT(p.x(), -0.12f);
      const Eigen::Vector3d w = st.worldFromScanner * p.cast<double>();
      EXPECT_LT(w.z(), 2.6 + 0.12);  // under the ceiling, within noise and jitter
    }
  }
}

TEST_F(PanTiltSession, BeamsPassTheWindowsOfRoomC) {
  // Station 2 (room C) looks at the south window (obliquely, from its north-east corner): 70 %
  // of the beams on the pane go out.
  ASSERT_NE(session_, nullptr);
  const auto& st = session_->stopAndGo().stations[1];
  const auto scan = session_->panTilt()->scan(st);
  int onPane = 0;
  for (const auto& p : scan.cloud.positions) {
    const Eigen::Vector3d w = st.worldFromScanner * p.cast<double>();
    onPane += w.y() < -0.05 && w.x() > 1.5 && w.x() < 2.7 && w.z() > 0.9 && w.z() < 2.1;
  }
  EXPECT_LT(scan.cloud.size(), 703u - 10u);
  EXPECT_GE(onPane, 3);  // the pane's 30 %
  EXPECT_LT(onPane, 25);
}

TEST_F(PanTiltSession, RangesMatchANoiseFreeCastWithinTheLidarLitesNoise) {
  ASSERT_NE(session_, nullptr);
  SimulationSettings settings = session_->settings();
  settings.pantilt.jitterDeg = 0.0;
  settings.pantilt.glassReturn = 1.0;  // every pane answers, as the noise-free cast sees it
  PanTiltModel model(session_->caster(), settings.pantilt, 6);
  const auto& st = session_->stopAndGo().stations[1];
  const auto scan = model.scan(st);
  // Without jitter the published points lie along the commanded directions: match each
  // point with its raster index through its direction.
  double sum2 = 0;
  std::size_t n = 0, next = 0;
  for (const auto& p : scan.cloud.positions) {
    const Eigen::Vector3d d = p.cast<double>().normalized();
    for (; next < settings.pantilt.pointsPerStation(); ++next) {
      double pan = 0, tilt = 0, t = 0;
      model.raster(next, pan, tilt, t);
      const Eigen::Vector3d c(std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan),
                              std::sin(tilt));
      if ((c - d).norm() < 1e-5) break;
    }
    ASSERT_LT(next, settings.pantilt.pointsPerStation());
    const double truth = model.trueRange(st, next++);
    ASSERT_TRUE(std::isfinite(truth));
    const double e = p.norm() - truth;
    EXPECT_LT(std::abs(e), 0.12);
    sum2 += e * e;
    ++n;
  }
  EXPECT_GT(n, 600u);
  const double sigma = std::sqrt(sum2 / n);
  EXPECT_GT(sigma, 0.02);  // 2.5 cm noise on a 1 cm grid
  EXPECT_LT(sigma, 0.031);
}

TEST_F(PanTiltSession, OdometryPacketsFollowEachLegWithTheSeedsErrors) {
  ASSERT_NE(session_, nullptr);
  const auto& plan = session_->stopAndGo();
  const auto& path = session_->scene().path;
  ASSERT_EQ(plan.packets.size(), path.size() - 1);
  double measured = 0, truth = 0;
  for (std::size_t i = 0; i < plan.packets.size(); ++i) {
    const auto& p = plan.packets[i];
    EXPECT_NEAR(p.trueDistance, (path[i + 1] - path[i]).norm(), 1e-9);
    EXPECT_NEAR(p.distance, p.trueDistance, 0.08 * p.trueDistance + 0.002);
    EXPECT_LT(std::abs(std::remainder(p.angle - p.trueAngle, 360.0)), 5.0);
    char o = 0;
    double cm = 0, deg = 0;
    ASSERT_EQ(std::sscanf(p.line().c_str(), "%c,%lf,%lf", &o, &cm, &deg), 3) << p.line();
    EXPECT_EQ(o, 'O');
    EXPECT_NEAR(cm, p.distance * 100, 0.051);
    EXPECT_NEAR(deg, p.angle, 0.051);
    measured += p.distance;
    truth += p.trueDistance;
  }
  EXPECT_NE(measured, truth);
  // Stations are reached after the legs before them: the packets interleave with the scans.
  EXPECT_LT(plan.packets[3].time, plan.stations[1].start);  // leg 3 ends at vertex 4
  EXPECT_GT(plan.packets[4].time, plan.stations[1].end);
}

TEST_F(PanTiltSession, BagOpensInDebianRosbagWithCloudsOdometryAndPacketLines) {
  ASSERT_NE(session_, nullptr);
  const auto dir = scratch("PanTiltSession");
  auto report = session_->record(dir);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_EQ(report->stations, 11u);
  EXPECT_EQ(report->rays, 11u * 703u);
  EXPECT_EQ(report->imuMessages, 0u);
  const std::string script =
      "import rosbag,sys\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "c={}\n"
      "for topic,m,t in b.read_messages():\n"
      "  c[topic]=c.get(topic,0)+1\n"
      "  if topic=='/pantilt/points': cloud=m\n"
      "  if topic=='/odometry_packets': line=m.data\n"
      "  if topic=='/odom': odom=m\n"
      "print(c.get('/pantilt/points',0),c.get('/odom',0),c.get('/odometry_packets',0),"
      "cloud.width,','.join(f.name for f in cloud.fields),cloud.header.frame_id,line,"
      "odom.child_frame_id)\n";
  std::ofstream(dir + "/check.py") << script;
  const auto out = run("/usr/bin/python3 " + dir + "/check.py " + dir + "/recording.bag 2>&1");
  std::istringstream in(out);
  std::size_t clouds = 0, odom = 0, lines = 0, width = 0;
  std::string fields, frame, line, child;
  in >> clouds >> odom >> lines >> width >> fields >> frame >> line >> child;
  const auto& plan = session_->stopAndGo();
  EXPECT_EQ(clouds, 11u) << out;
  EXPECT_EQ(odom, plan.packets.size() + 1) << out;
  EXPECT_EQ(lines, plan.packets.size()) << out;
  EXPECT_EQ(width, session_->panTilt()->scan(plan.stations.back()).cloud.size()) << out;
  EXPECT_EQ(fields, "x,y,z,intensity") << out;
  EXPECT_EQ(frame, "pantilt") << out;
  EXPECT_EQ(line, plan.packets.back().line()) << out;
  EXPECT_EQ(child, "pantilt") << out;
  std::ifstream sj(dir + "/stations.json");
  const auto j = nlohmann::json::parse(sj);
  EXPECT_EQ(j["stations"].size(), 11u);
  EXPECT_EQ(j["packets"].size(), plan.packets.size());
  std::filesystem::remove_all(dir);
}

TEST(HokuyoBagTest, BagOpensInDebianRosbagAndRigJsonHasTheExtrinsics) {
  SimulationSettings settings;
  settings.duration = 1.5;
  settings.epoch = 2;
  settings.writeReference = false;
  auto session = makeSession("seminar-epochs", settings);
  ASSERT_NE(session, nullptr);
  const auto dir = scratch("HokuyoBagTest");
  auto report = session->record(dir);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_EQ(report->scans, 3u * 60u);
  const std::string script =
      "import rosbag,sys\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "c={}\n"
      "for topic,m,t in b.read_messages():\n"
      "  c[topic]=c.get(topic,0)+1\n"
      "  if topic=='/scan_left': s=m\n"
      "print(c.get('/scan_front',0),c.get('/scan_left',0),c.get('/scan_right',0),"
      "c.get('/odom',0)>0,len(s.ranges),s.header.frame_id,len(s.intensities))\n";
  std::ofstream(dir + "/check.py") << script;
  const auto out = run("/usr/bin/python3 " + dir + "/check.py " + dir + "/recording.bag 2>&1");
  std::istringstream in(out);
  std::size_t front = 0, left = 0, right = 0, beams = 0, intensities = 0;
  std::string odom, frame;
  in >> front >> left >> right >> odom >> beams >> frame >> intensities;
  EXPECT_EQ(front, 60u) << out;
  EXPECT_EQ(left, 60u) << out;
  EXPECT_EQ(right, 60u) << out;
  EXPECT_EQ(odom, "True") << out;
  EXPECT_EQ(beams, 1081u) << out;
  EXPECT_EQ(frame, "laser_left") << out;
  EXPECT_EQ(intensities, 1081u) << out;
  std::ifstream rj(dir + "/rig.json");
  const auto rig = nlohmann::json::parse(rj);
  EXPECT_EQ(rig["trajectoryFrame"], "base_link");
  const auto mounts = hokuyoMounts();
  ASSERT_EQ(rig["frames"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& f = rig["frames"][i];
    EXPECT_EQ(f["frame"], mounts[i].frameId);
    const Eigen::Quaterniond q(mounts[i].baseFromScanner.linear());
    const auto& jq = f["parentFromFrame"]["quaternion"];
    EXPECT_NEAR(std::abs(q.x() * jq[0].get<double>() + q.y() * jq[1].get<double>() +
                         q.z() * jq[2].get<double>() + q.w() * jq[3].get<double>()),
                1.0, 1e-9);
  }
  std::ifstream tj(dir + "/truth.json");
  const auto truth = nlohmann::json::parse(tj);
  EXPECT_EQ(truth["epoch"], 2);
  EXPECT_EQ(truth["changes"].size(), 8u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace traverse::sim
