// Loss injection (occlusion, spin, jump), the webcams' motion blur and the seed-003 rover
// (two RPLidar A1 and wheel odometry).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "TestData.hpp"
#include "io/bag/BagClouds.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

std::unique_ptr<Session> makeSession(const std::string& scene, SimulationSettings settings) {
  auto loaded = loadScene(scene);
  EXPECT_TRUE(loaded.ok());
  auto session = Session::create(*loaded, settings);
  EXPECT_TRUE(session.ok()) << session.error().message;
  return session.ok() ? std::move(session.value()) : nullptr;
}

double yawAt(const Trajectory& traj, double t) {
  const Eigen::Matrix3d R = traj.at(t)->transform().linear();
  return std::atan2(R(1, 0), R(0, 0));
}

const LossEvent* find(const std::vector<LossEvent>& events, LossKind kind) {
  for (const auto& e : events) {
    if (e.kind == kind) return &e;
  }
  return nullptr;
}

class LossTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimulationSettings settings;
    settings.rig = "backpack-vlp16";
    settings.duration = 16.0;
    settings.seed = 5;
    settings.writeReference = false;
    settings.cameras.enabled = false;
    settings.loss.kinds = {LossKind::Occlusion, LossKind::Spin, LossKind::Jump};
    session_ = makeSession("corridor-55m", settings).release();
  }
  static void TearDownTestSuite() { delete session_; }
  static Session* session_;
};
Session* LossTest::session_ = nullptr;

TEST_F(LossTest, EventsArePlacedInOrderWithoutOverlap) {
  ASSERT_NE(session_, nullptr);
  const auto& e = session_->losses();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].kind, LossKind::Occlusion);
  EXPECT_EQ(e[1].kind, LossKind::Spin);
  EXPECT_EQ(e[2].kind, LossKind::Jump);
  const double t0 = session_->groundTruth().startTime();
  EXPECT_GE(e[0].time, t0 + 2.0);
  for (std::size_t i = 1; i < e.size(); ++i) EXPECT_GE(e[i].time, e[i - 1].time + e[i - 1].duration);
  EXPECT_LE(e[2].time + e[2].duration, session_->groundTruth().endTime() - 1.0);
  EXPECT_DOUBLE_EQ(e[0].duration, 3.0);
  EXPECT_DOUBLE_EQ(e[1].duration, 2.0);
  // A 1.5 m jump at walking speed (1.0-1.4 m/s) skips 1.0-1.6 s.
  EXPECT_GT(e[2].duration, 1.0);
  EXPECT_LT(e[2].duration, 1.7);
}

TEST_F(LossTest, SpinTurnsAtAboutThreeRadiansPerSecondAndComesBack) {
  ASSERT_NE(session_, nullptr);
  const auto* spin = find(session_->losses(), LossKind::Spin);
  ASSERT_NE(spin, nullptr);
  const auto& gt = session_->groundTruth();
  const double mid = spin->time + spin->duration / 2, h = 0.05;
  double rate = yawAt(gt, mid + h) - yawAt(gt, mid - h);
  rate = std::atan2(std::sin(rate), std::cos(rate)) / (2 * h);
  EXPECT_GT(std::abs(rate), 3.0);
  EXPECT_LT(std::abs(rate), 3.6);
  // A full turn: the heading after the spin is the walk's again (corridor-55m is straight
  // here; the gait twists the torso by ~1 deg).
  const double before = yawAt(gt, spin->time - 0.2), after = yawAt(gt, spin->time + spin->duration + 0.2);
  EXPECT_LT(std::abs(std::remainder(after - before, 2 * 3.14159265358979)), 0.1);
}

TEST_F(LossTest, OccludedSweepsReturnOnlyTheCoverWithinHalfAMetre) {
  ASSERT_NE(session_, nullptr);
  const auto* occ = find(session_->losses(), LossKind::Occlusion);
  ASSERT_NE(occ, nullptr);
  const double period = session_->settings().lidar.sweepDuration();
  const double t0 = session_->settings().startTime;
  const auto inside = static_cast<std::size_t>(std::ceil((occ->time - t0) / period)) + 2;
  const auto before = static_cast<std::size_t>((occ->time - t0) / period) - 2;
  const auto covered = session_->sweep(inside);
  const auto normal = session_->sweep(before);
  EXPECT_LT(covered.cloud.size(), normal.cloud.size() / 4);
  EXPECT_GT(covered.cloud.size(), 0u);
  for (const auto& p : covered.cloud.positions) EXPECT_LE(p.norm(), 0.5f + 1e-4f);
  bool anyFar = false;
  for (const auto& p : normal.cloud.positions) anyFar = anyFar || p.norm() > 2.0f;
  EXPECT_TRUE(anyFar);
}

TEST_F(LossTest, JumpSkipsTheRecordingAndLossesJsonListsTheEvents) {
  ASSERT_NE(session_, nullptr);
  const std::string dir =
      traverse::test::processScratchDir("LossTest");
  std::filesystem::remove_all(dir);
  auto report = session_->record(dir);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_GT(report->skippedMessages, 0u);
  std::ifstream in(dir + "/losses.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["events"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& e = j["events"][i];
    EXPECT_EQ(e["kind"], lossKindName(session_->losses()[i].kind));
    EXPECT_NEAR(e["time"].get<double>(), session_->losses()[i].time, 1e-4);
    EXPECT_NEAR(e["duration"].get<double>(), session_->losses()[i].duration, 1e-6);
  }
  const auto* jump = find(session_->losses(), LossKind::Jump);
  auto clouds = readBagClouds(dir + "/recording.bag", "/velodyne_points");
  ASSERT_TRUE(clouds.ok()) << clouds.error().message;
  double largest = 0.0;
  for (std::size_t i = 0; i + 1 < clouds->size(); ++i) {
    const double a = (*clouds)[i].stamp, b = (*clouds)[i + 1].stamp;
    EXPECT_FALSE(jump->covers(a)) << a;
    const auto pa = session_->groundTruth().at(a), pb = session_->groundTruth().at(b);
    largest = std::max(largest, (pb->translation - pa->translation).norm());
  }
  // Consecutive sweeps are ~0.13 m apart, except across the gap: 1.5 m plus a sweep.
  EXPECT_GT(largest, 1.5);
  EXPECT_LT(largest, 1.9);
  std::filesystem::remove_all(dir);
}

TEST(LossSettingsTest, TooShortRecordingsAndUnknownKindsAreClearErrors) {
  EXPECT_FALSE(parseLossKinds("teleport").ok());
  auto kinds = parseLossKinds("spin,jump");
  ASSERT_TRUE(kinds.ok());
  EXPECT_EQ(kinds->size(), 2u);
  auto scene = loadScene("lab-13m");
  SimulationSettings settings;
  settings.duration = 5.0;
  settings.loss.kinds = {LossKind::Occlusion, LossKind::Jump};  // a rover jump lasts ~5 s
  auto session = Session::create(*scene, settings);
  ASSERT_FALSE(session.ok());
  EXPECT_EQ(session.error().kind, ErrorKind::Invalid);
  EXPECT_NE(session.error().message.find("--duration"), std::string::npos);
}

TEST(CameraTest, FramesAreTexturedAndBlurGrowsWithAngularSpeed) {
  SimulationSettings settings;
  settings.rig = "backpack-vlp16";
  settings.duration = 9.0;
  settings.seed = 3;
  settings.loss.kinds = {LossKind::Spin};
  auto session = makeSession("corridor-55m", settings);
  ASSERT_NE(session, nullptr);
  ASSERT_EQ(session->cameraMounts().size(), 2u);
  const auto& cams = session->cameras();
  EXPECT_EQ(cams.frameCount(), 45u);
  const auto* spin = find(session->losses(), LossKind::Spin);
  ASSERT_NE(spin, nullptr);
  double walking = 0, spinning = 0, sharpWalk = 0, sharpSpin = 0;
  int nw = 0, ns = 0;
  for (std::size_t k = 0; k < cams.frameCount(); ++k) {
    const double t = cams.frameTime(k);
    const bool inSpin = t > spin->time + 0.2 && t < spin->time + spin->duration - 0.2;
    const bool cruising = t > settings.startTime + 1.5 && t < spin->time - 0.3;
    if (!inSpin && !cruising) continue;
    const auto frame = cams.render(session->cameraMounts()[0], 0, k);
    if (k % 4 == 0) {  // decodes to a textured, non-blank picture
      const cv::Mat img = cv::imdecode(frame.jpeg, cv::IMREAD_GRAYSCALE);
      ASSERT_EQ(img.cols, 640);
      ASSERT_EQ(img.rows, 480);
      cv::Scalar mean, sd;
      cv::meanStdDev(img, mean, sd);
      EXPECT_GT(mean[0], 20.0);
      EXPECT_GT(sd[0], 8.0);
    }
    (inSpin ? spinning : walking) += frame.blurLength;
    (inSpin ? sharpSpin : sharpWalk) += frame.sharpness;
    ++(inSpin ? ns : nw);
  }
  ASSERT_GT(nw, 2);
  ASSERT_GT(ns, 2);
  walking /= nw;
  spinning /= ns;
  // 3.3 rad/s x 20 ms x 554 px focal length = ~37 px; walking: a few px at most.
  EXPECT_GT(spinning, 25.0);
  EXPECT_LT(spinning, 45.0);
  EXPECT_LT(walking, 5.0);
  EXPECT_LT(sharpSpin / ns, 0.5 * sharpWalk / nw);
}

class RoverTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimulationSettings settings;  // lab-13m defaults to the seed's rover
    settings.duration = 6.0;
    settings.seed = 9;
    session_ = makeSession("lab-13m", settings).release();
  }
  static void TearDownTestSuite() { delete session_; }
  static Session* session_;
};
Session* RoverTest::session_ = nullptr;

TEST_F(RoverTest, DefaultRigOfTheLabIsTheRoverAtRoverSpeed) {
  ASSERT_NE(session_, nullptr);
  EXPECT_EQ(session_->rig(), "rover-2d");
  EXPECT_GE(session_->walk().speed, 0.2);
  EXPECT_LE(session_->walk().speed, 0.4);
  EXPECT_NEAR(session_->groundTruth().poses().front().translation.z(), 0.25, 0.01);
  EXPECT_TRUE(session_->cameraMounts().empty());
  ASSERT_NE(session_->horizontalScanner(), nullptr);
  EXPECT_EQ(session_->horizontalScanner()->scanCount(), static_cast<std::size_t>(6.0 * 5.5));
}

TEST_F(RoverTest, HorizontalScansHave360BeamsWithOnePercentNoise) {
  ASSERT_NE(session_, nullptr);
  const auto* h = session_->horizontalScanner();
  double sum2 = 0;
  int n = 0;
  for (std::size_t k = 3; k < 30; k += 9) {
    const auto scan = h->scan(k, "laser_horizontal");
    ASSERT_EQ(scan.ranges.size(), 360u);
    EXPECT_NEAR(scan.angleIncrement, 2 * 3.14159265 / 360, 1e-6);
    EXPECT_NEAR(scan.scanTime, 1 / 5.5, 1e-6);
    int finite = 0;
    for (int b = 0; b < 360; ++b) {
      const float truth = h->trueRange(k, b);
      if (!std::isfinite(scan.ranges[b])) continue;
      ++finite;
      ASSERT_TRUE(std::isfinite(truth));
      EXPECT_LE(scan.ranges[b], 12.0f);
      const double rel = (scan.ranges[b] - truth) / truth;
      EXPECT_LT(std::abs(rel), 0.05) << b;
      sum2 += rel * rel;
      ++n;
    }
    EXPECT_GT(finite, 340);  // closed lab, 0.25 m up: walls and furniture all round
  }
  const double sigma = std::sqrt(sum2 / n);
  EXPECT_GT(sigma, 0.007);
  EXPECT_LT(sigma, 0.013);
}

TEST_F(RoverTest, VerticalScannerSeesTheSectionFloorToCeiling) {
  ASSERT_NE(session_, nullptr);
  const auto* v = session_->verticalScanner();
  ASSERT_NE(v, nullptr);
  const auto T_bv = roverVerticalExtrinsics();
  const std::size_t k = 20;
  const auto scan = v->scan(k, "laser_vertical");
  const double t0 = scan.header.stamp.toSec();
  int onShell = 0, finite = 0;
  double minZ = 10, maxZ = -10;
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    if (!std::isfinite(scan.ranges[b])) continue;
    ++finite;
    const double a = scan.angleMin + b * scan.angleIncrement;
    const Eigen::Vector3d local(scan.ranges[b] * std::cos(a), scan.ranges[b] * std::sin(a), 0);
    const Eigen::Vector3d inBase = T_bv * local;
    EXPECT_NEAR(inBase.x(), 0.10, 1e-6);  // the scan plane is the rover's YZ plane
    const auto pose = session_->groundTruth().at(t0 + b * scan.timeIncrement);
    const Eigen::Vector3d w = pose->transform() * inBase;
    minZ = std::min(minZ, w.z());
    maxZ = std::max(maxZ, w.z());
    const double tol = 0.04;
    if (std::abs(w.z()) < tol || std::abs(w.z() - 2.3) < tol || std::abs(w.y()) < tol ||
        std::abs(w.y() - 5.5) < tol || w.z() < 0.75 + tol) {
      ++onShell;
    }
  }
  EXPECT_GT(finite, 300);
  EXPECT_LT(minZ, 0.05);   // floor
  EXPECT_GT(maxZ, 2.25);   // ceiling
  EXPECT_GT(onShell, finite * 9 / 10);
}

TEST_F(RoverTest, WheelOdometryDriftsInScaleAndHeading) {
  ASSERT_NE(session_, nullptr);
  const auto& gt = session_->groundTruth();
  const auto odom = simulateOdometry(gt, session_->settings().odometry, 9);
  EXPECT_NEAR(static_cast<double>(odom.size()), 6.0 * 20 + 1, 1);
  double length = 0;
  for (std::size_t i = 1; i < odom.size(); ++i) {
    length += std::hypot(odom[i].position.x - odom[i - 1].position.x,
                         odom[i].position.y - odom[i - 1].position.y);
  }
  const double truth = (gt.poses().back().translation - gt.poses().front().translation).norm();
  EXPECT_GT(std::abs(length / truth - 1), 1e-4);  // never exact
  EXPECT_LT(std::abs(length / truth - 1), 0.1);
  EXPECT_EQ(odom.front().header.frameId, "odom");
  EXPECT_EQ(odom.front().childFrameId, "base_link");
}

// A rover bag carries its extrinsics like a real ROS recording: one latched /tf_static
// message at the recording start with rig.json's frames, which python3-rosbag reads.
TEST(RoverBagTest, TfStaticHoldsRigJsonsFramesAndDebianRosbagReadsIt) {
  SimulationSettings settings;  // lab-13m defaults to the seed's rover
  settings.duration = 2.0;
  settings.writeReference = false;
  settings.roverMount = {0.12, 0.01, -0.07, 2.0, -88.0};  // not the build's mount
  auto session = makeSession("lab-13m", settings);
  ASSERT_NE(session, nullptr);
  const auto dir = test::scratchDir();
  ASSERT_TRUE(session->record(dir).ok());
  const std::string script =
      "import rosbag,sys\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "c=[x for x in b._connections.values() if x.topic=='/tf_static'][0]\n"
      "ms=list(b.read_messages(topics=['/tf_static']))\n"
      "m=ms[0][1]\n"
      "print(len(ms),c.header['latching'].decode(),c.datatype,ms[0][2]==ms[0][1].transforms[0]"
      ".header.stamp,abs(ms[0][2].to_sec()-b.get_start_time())<1e-9)\n"
      "for x in m.transforms:\n"
      "  t=x.transform.translation; q=x.transform.rotation\n"
      "  print(x.header.frame_id,x.child_frame_id,'%.12f %.12f %.12f %.12f %.12f %.12f %.12f'%"
      "(t.x,t.y,t.z,q.x,q.y,q.z,q.w))\n";
  std::ofstream(dir + "/check.py") << script;
  const auto out = test::commandOutput("/usr/bin/python3 " + dir + "/check.py " + dir +
                                       "/recording.bag 2>&1");
  std::istringstream in(out);
  std::size_t count = 0;
  std::string latching, type, stampIsRecordTime, atStart;
  in >> count >> latching >> type >> stampIsRecordTime >> atStart;
  EXPECT_EQ(count, 1u) << out;
  EXPECT_EQ(latching, "1") << out;
  EXPECT_EQ(type, "tf2_msgs/TFMessage") << out;
  EXPECT_EQ(stampIsRecordTime, "True") << out;
  EXPECT_EQ(atStart, "True") << out;
  std::ifstream rj(dir + "/rig.json");
  const auto rig = nlohmann::json::parse(rj);
  ASSERT_EQ(rig["frames"].size(), 2u);
  for (const auto& f : rig["frames"]) {
    std::string parent, child;
    std::vector<double> v(7);
    in >> parent >> child;
    for (double& x : v) in >> x;
    EXPECT_EQ(parent, f["parent"]) << out;
    EXPECT_EQ(child, f["frame"]) << out;
    const auto t = f["parentFromFrame"]["translation"].get<std::vector<double>>();
    const auto q = f["parentFromFrame"]["quaternion"].get<std::vector<double>>();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[i], t[i], 1e-9) << child;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(v[3 + i], q[i], 1e-9) << child;
  }
  // Our reader decodes the same message; the vertical frame is the simulated mount.
  auto bag = BagReader::open(dir + "/recording.bag");
  ASSERT_TRUE(bag.ok());
  BagQuery q;
  q.topics = {"/tf_static"};
  std::vector<msg::TFMessage> read;
  ASSERT_TRUE(bag->read(q, [&](const BagMessageView& m) -> Status {
                   auto tf = ros::decode<msg::TFMessage>(m.data, m.size);
                   if (tf) read.push_back(*tf);
                   return tf ? Status{} : Status(tf.error());
                 }).ok());
  ASSERT_EQ(read.size(), 1u);
  ASSERT_EQ(read[0].transforms.size(), 2u);
  const auto& v = read[0].transforms[1];
  EXPECT_EQ(v.childFrameId, "laser_vertical");
  const Eigen::Isometry3d T = settings.roverMount.baseFromVertical();
  EXPECT_NEAR(v.transform.translation.x, 0.12, 1e-12);
  EXPECT_NEAR(v.transform.translation.z, -0.07, 1e-12);
  const Eigen::Quaterniond qv(v.transform.rotation.w, v.transform.rotation.x,
                              v.transform.rotation.y, v.transform.rotation.z);
  EXPECT_LT(qv.angularDistance(Eigen::Quaterniond(T.linear())), 1e-12);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace traverse::sim
