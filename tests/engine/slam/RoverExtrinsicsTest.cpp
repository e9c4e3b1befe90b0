// Where the rover-2d profile takes the vertical scanner's extrinsics from (docs/rig.md):
// --rig FILE > the bag's /tf_static (+ unchanging /tf) > rig.json beside the bag > the
// seed-003 build default. On the simulated lab-13m session (the bag carries /tf_static and
// rig.json beside it) and on copies of its bag with /tf_static removed, replaced or moved
// to /tf (BagReader -> BagWriter, no hand-edited bags), plus a lab-13m simulated with a
// re-mounted vertical scanner, where only the right extrinsics put the floor where it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "SimSessions.hpp"
#include "TestData.hpp"
#include "core/Trajectory.hpp"
#include "io/bag/BagReader.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/Simulator.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"
#include "slam/rover/RoverExtrinsics.hpp"

namespace traverse::slam {
namespace {

namespace fs = std::filesystem;
using rover::internal::chainBetween;
using rover::internal::FrameLink;
using rover::internal::StaticTransforms;

Eigen::Isometry3d pose(double x, double y, double z, double yawDeg, double pitchDeg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(yawDeg * M_PI / 180, Eigen::Vector3d::UnitZ()));
  T.rotate(Eigen::AngleAxisd(pitchDeg * M_PI / 180, Eigen::Vector3d::UnitY()));
  return T;
}

bool near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < tol;
}

msg::TransformStamped stamped(const std::string& parent, const std::string& child,
                              const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d& p = T.translation();
  return {{0, {}, parent}, child, {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}}};
}

TEST(RoverExtrinsicsChain, BothUnderBaseLinkOrOneUnderTheOther) {
  const Eigen::Isometry3d T_b_h = pose(0.02, 0, 0.25, 0, 0), T_b_v = pose(0.1, 0, 0.2, 0, -90);
  const std::vector<FrameLink> siblings = {{"base_link", "laser_horizontal", T_b_h},
                                           {"base_link", "laser_vertical", T_b_v}};
  auto a = chainBetween(siblings, "laser_horizontal", "laser_vertical");
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(near(*a, T_b_h.inverse() * T_b_v, 1e-12));
  const std::vector<FrameLink> nested = {{"base_link", "laser_horizontal", T_b_h},
                                         {"laser_horizontal", "laser_vertical", *a}};
  auto b = chainBetween(nested, "laser_horizontal", "laser_vertical");
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(near(*b, *a, 1e-12));
  auto reverse = chainBetween(nested, "laser_vertical", "laser_horizontal");
  ASSERT_TRUE(reverse.ok());
  EXPECT_TRUE(near(*reverse, a->inverse(), 1e-12));
  // The horizontal scanner is base_link itself (its scans say frame_id "base_link").
  auto c = chainBetween(siblings, "base_link", "laser_vertical");
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(near(*c, T_b_v, 1e-12));
  auto none = chainBetween(siblings, "laser_horizontal", "laser");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message, "no chain of frames joins laser_horizontal and laser");
  // A cycle (a broken tree) ends the walk instead of looping.
  const std::vector<FrameLink> cycle = {{"a", "b", T_b_h}, {"b", "a", T_b_h}};
  EXPECT_FALSE(chainBetween(cycle, "a", "c").ok());
}

TEST(RoverExtrinsicsChain, OnlyTfTransformsThatNeverChangeCount) {
  StaticTransforms tf;
  for (int k = 0; k < 5; ++k) {
    msg::TFMessage m;
    m.transforms.push_back(stamped("odom", "base_link", pose(0.1 * k, 0, 0, 0, 0)));
    m.transforms.push_back(stamped("/base_link", "laser_vertical", pose(0.1, 0, -0.05, 0, -90)));
    tf.add(m, false);
  }
  const auto links = tf.unchangingTf();
  ASSERT_EQ(links.size(), 1u);              // odom -> base_link moved
  EXPECT_EQ(links[0].parent, "base_link");  // tf1's leading slash dropped
  EXPECT_EQ(links[0].child, "laser_vertical");
  EXPECT_TRUE(tf.tfStatic().empty());
}

// A copy of the bag `from` without its /tf_static; with `tfStatic` latched at the start
// instead, and/or `onTf` published on /tf every 0.1 s beside a moving odom -> base_link.
struct BagEdit {
  std::optional<msg::TFMessage> tfStatic, onTf;
};

void copyBag(const std::string& from, const std::string& to, const BagEdit& edit) {
  auto in = BagReader::open(from);
  ASSERT_TRUE(in.ok()) << in.error().message;
  fs::create_directories(fs::path(to).parent_path());
  auto out = BagWriter::open(to);
  ASSERT_TRUE(out.ok()) << out.error().message;
  std::map<std::uint32_t, std::uint32_t> ids;
  for (const auto& c : in->connections()) {
    if (c.topic == "/tf_static") continue;
    ids[c.id] =
        out->addConnection(c.topic, c.type, c.md5sum, c.messageDefinition, c.callerid, c.latching);
  }
  const auto& tfType = ros::typeInfo<msg::TFMessage>();
  const msg::Time start = in->info().start;
  if (edit.tfStatic) {
    const auto id = out->addConnection("/tf_static", tfType.type, tfType.md5sum, tfType.definition,
                                       "/test", true);
    ASSERT_TRUE(out->write(id, start, ros::encode(*edit.tfStatic)).ok());
  }
  const auto tfId =
      out->addConnection("/tf", tfType.type, tfType.md5sum, tfType.definition, "/test");
  std::uint64_t next = start.toNsec(), k = 0;
  auto st = in->read({}, [&](const BagMessageView& m) -> Status {
    for (; edit.onTf && m.time.toNsec() >= next; next += 100'000'000ull, ++k) {
      msg::TFMessage tf = *edit.onTf;
      tf.transforms.insert(tf.transforms.begin(),
                           stamped("odom", "base_link", pose(0.01 * k, 0, 0, 0, 0)));
      for (auto& t : tf.transforms) t.header.stamp = msg::Time::fromNsec(next);
      TRAVERSE_TRY(out->write(tfId, msg::Time::fromNsec(next), ros::encode(tf)));
    }
    const auto it = ids.find(m.connection->id);
    return it == ids.end() ? Status{} : out->write(it->second, m.time, m.data, m.size);
  });
  ASSERT_TRUE(st.ok()) << st.error().message;
  ASSERT_TRUE(out->close().ok());
}

msg::TFMessage tfOf(const sim::RoverMountSettings& mount) {
  return sim::roverTfStatic(mount, 0.0);
}

struct RoverRun {
  bool ok = false;
  SlamResult result;
  nlohmann::json extrinsics;  // report.json's rover.extrinsics
  std::vector<std::string> warnings;
  PointCloud cloud;
};

class RoverExtrinsicsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimulationSettings s;  // the lab session of RoverSlamTest (the same cache entry)
    s.rig = "rover-2d";
    s.seed = 3;
    s.writeReference = false;
    lab_ = new std::string(test::simulatedSession("lab-13m", s));
    s.roverMount = kRemounted;
    remounted_ = new std::string(test::simulatedSession("lab-13m", s));
    root_ = new std::string(test::processScratchDir("RoverExtrinsicsTest"));
  }
  static void TearDownTestSuite() {
    delete lab_;
    delete remounted_;
    delete root_;
  }

  // Runs rover-2d on `bag` into <root>/<name>; `rig` is --rig; `interval` [s] keeps a run
  // short where only the extrinsics matter.
  static RoverRun run(const std::string& bag, const std::string& name, const std::string& rig = {},
                      double interval = 0) {
    SlamConfig c;
    c.profile = "rover-2d";
    c.bagPath = bag;
    c.rigPath = rig;
    if (interval > 0) c.intervals = {{0, interval}};
    RoverRun r;
    const Progress progress({}, [&](const std::string& w) { r.warnings.push_back(w); });
    const std::string out = *root_ + "/" + name;
    auto res = runSlam(c, out, progress);
    EXPECT_TRUE(res.ok()) << (res ? "" : res.error().message);
    if (!res) return r;
    r.ok = true;
    r.result = std::move(*res);
    std::ifstream report(out + "/report.json");
    r.extrinsics = nlohmann::json::parse(report)["rover"]["extrinsics"];
    auto cloud = readCloudFile(out + "/cloud.ply");
    EXPECT_TRUE(cloud.ok());
    if (cloud) r.cloud = std::move(*cloud);
    return r;
  }
  static std::string folder(const std::string& name) {
    const std::string dir = *root_ + "/bags/" + name;
    fs::create_directories(dir);
    return dir;
  }
  static void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
  }
  // report.json's T_h_v.
  static Eigen::Isometry3d reported(const nlohmann::json& e) {
    const auto t = e["horizontalFromVertical"]["translation"].get<std::vector<double>>();
    const auto q = e["horizontalFromVertical"]["quaternion"].get<std::vector<double>>();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(t[0], t[1], t[2]));
    T.rotate(Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
    return T;
  }
  // Median z [m] of the cloud's floor points (the map's z = 0 is the horizontal scan plane,
  // 0.25 m above the lab floor; only the vertical scanner sees the floor).
  static double floorHeight(const PointCloud& cloud) {
    std::vector<float> z;
    for (const auto& p : cloud.positions) {
      if (p.z() > -0.4f && p.z() < -0.1f) z.push_back(p.z());
    }
    if (z.empty()) return 0;
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    return z[z.size() / 2];
  }
  static void expectSameResult(const RoverRun& a, const RoverRun& b) {
    ASSERT_EQ(a.result.trajectory.size(), b.result.trajectory.size());
    for (std::size_t i = 0; i < a.result.trajectory.size(); ++i) {
      const auto& p = a.result.trajectory[i];
      const auto& q = b.result.trajectory[i];
      EXPECT_NEAR(p.time, q.time, 1e-9);
      EXPECT_LT((p.translation - q.translation).norm(), 1e-6) << i;
      EXPECT_LT(p.rotation.angularDistance(q.rotation), 1e-6) << i;
    }
    ASSERT_EQ(a.cloud.size(), b.cloud.size());
    float worst = 0;
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
      worst = std::max(worst, (a.cloud.positions[i] - b.cloud.positions[i]).norm());
    }
    EXPECT_LT(worst, 1e-6f);
  }

  static constexpr sim::RoverMountSettings kRemounted{0.12, 0.01, -0.07, 2.0, -88.0};
  static std::string *lab_, *remounted_, *root_;
};

std::string* RoverExtrinsicsTest::lab_ = nullptr;
std::string* RoverExtrinsicsTest::remounted_ = nullptr;
std::string* RoverExtrinsicsTest::root_ = nullptr;

// (a) The same survey gives the same trajectory, cloud and ATE whether its extrinsics are
// in /tf_static only or in rig.json only.
TEST_F(RoverExtrinsicsTest, TfStaticAloneGivesTheResultOfTheEquivalentRigJson) {
  const std::string tfOnly = folder("tf-only"), rigOnly = folder("rig-only");
  fs::copy_file(*lab_ + "/recording.bag", tfOnly + "/recording.bag");
  copyBag(*lab_ + "/recording.bag", rigOnly + "/recording.bag", {});
  fs::copy_file(*lab_ + "/rig.json", rigOnly + "/rig.json");
  const auto a = run(tfOnly + "/recording.bag", "tf-only");
  const auto b = run(rigOnly + "/recording.bag", "rig-only");
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.extrinsics["source"], "/tf_static in the bag");
  EXPECT_EQ(b.extrinsics["source"], "rig.json beside the bag (" + rigOnly + "/rig.json)");
  EXPECT_TRUE(a.warnings.empty() && b.warnings.empty());
  EXPECT_TRUE(near(reported(a.extrinsics), sim::roverVerticalExtrinsics(), 1e-9));
  EXPECT_TRUE(near(reported(b.extrinsics), sim::roverVerticalExtrinsics(), 1e-9));
  expectSameResult(a, b);
  auto gt = readTum(*lab_ + "/trajectory_gt.tum");
  ASSERT_TRUE(gt.ok());
  auto ateA = absoluteTrajectoryError(a.result.trajectory, *gt);
  auto ateB = absoluteTrajectoryError(b.result.trajectory, *gt);
  ASSERT_TRUE(ateA.ok() && ateB.ok());
  EXPECT_NEAR(ateA->rmse, ateB->rmse, 1e-6);
  std::cout << "lab-13m: ATE " << ateA->rmse << " m from /tf_static, " << ateB->rmse
            << " m from rig.json; " << a.cloud.size() << " cloud points, floor at "
            << floorHeight(a.cloud) << " m\n";
}

// Static frames published on /tf (robot_state_publisher's way) count; a moving one not.
TEST_F(RoverExtrinsicsTest, UnchangingTfTransformsGiveTheExtrinsics) {
  const std::string dir = folder("static-tf");
  copyBag(*lab_ + "/recording.bag", dir + "/recording.bag", {std::nullopt, tfOf({})});
  const auto r = run(dir + "/recording.bag", "static-tf", {}, 20.0);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.extrinsics["source"], "static /tf in the bag");
  EXPECT_TRUE(near(reported(r.extrinsics), sim::roverVerticalExtrinsics(), 1e-9));
  EXPECT_TRUE(r.warnings.empty());
}

// (b) A rig.json beside the bag that is not a Traverse rig is a warning, never an error:
// the run goes on with the build default (or the bag's /tf_static) and says so.
TEST_F(RoverExtrinsicsTest, ForeignRigJsonBesideTheBagIsAWarningNotAnError) {
  const std::map<std::string, std::string> foreign = {
      {"other-schema", R"({"sensors": []})"},
      {"not-json", "{\"frames\": [ {\"frame\": "},
      {"bad-frame", R"({"frames": [{"frame": "laser_vertical", "parent": "base_link",
          "parentFromFrame": {"translation": [0.1, 0], "quaternion": [0, 0, 0, 1]}}]})"},
      {"other-frames", R"({"frames": [{"frame": "camera", "parent": "base_link",
          "parentFromFrame": {"translation": [0, 0, 0], "quaternion": [0, 0, 0, 1]}}]})"}};
  for (const auto& [name, text] : foreign) {
    const std::string dir = folder("foreign-" + name);
    copyBag(*lab_ + "/recording.bag", dir + "/recording.bag", {});
    writeText(dir + "/rig.json", text);
    const auto r = run(dir + "/recording.bag", "foreign-" + name, {}, 10.0);
    ASSERT_TRUE(r.ok) << name;
    EXPECT_EQ(r.extrinsics["source"], "seed-003 build default") << name;
    ASSERT_EQ(r.warnings.size(), 1u) << name;
    EXPECT_EQ(r.extrinsics["warnings"].size(), 1u) << name;
    EXPECT_EQ(r.extrinsics["warnings"][0], r.warnings[0]);
    EXPECT_NE(r.warnings[0].find(dir + "/rig.json"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("ignored"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("seed-003 build default, T_h_v = (0.100, 0.000, -0.050) m, "
                                 "90.0 deg about (0.00, -1.00, 0.00)"),
              std::string::npos)
        << r.warnings[0];
    EXPECT_TRUE(near(reported(r.extrinsics), sim::roverVerticalExtrinsics(), 1e-9));
    std::cout << "  " << name << ": " << r.warnings[0] << "\n";
  }
  // Beside a bag with /tf_static, the warning states the bag's values, which are used.
  const std::string dir = folder("foreign-with-tf");
  fs::copy_file(*remounted_ + "/recording.bag", dir + "/recording.bag");
  writeText(dir + "/rig.json", R"({"sensors": [{"name": "lidar"}]})");
  const auto r = run(dir + "/recording.bag", "foreign-with-tf", {}, 10.0);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.extrinsics["source"], "/tf_static in the bag");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("is ignored: the vertical scanner's extrinsics are from "
                               "/tf_static in the bag, T_h_v = (0.120, 0.010, -0.070) m"),
            std::string::npos)
      << r.warnings[0];
  EXPECT_TRUE(near(reported(r.extrinsics), kRemounted.baseFromVertical(), 1e-9));
  // A Traverse rig.json that disagrees with the bag's /tf_static: the bag wins, a warning says.
  const std::string stale = folder("stale-rig");
  fs::copy_file(*remounted_ + "/recording.bag", stale + "/recording.bag");
  fs::copy_file(*lab_ + "/rig.json", stale + "/rig.json");
  const auto s = run(stale + "/recording.bag", "stale-rig", {}, 10.0);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.extrinsics["source"], "/tf_static in the bag");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].rfind("rig.json beside the bag (T_h_v = (0.100, 0.000, -0.050) m", 0), 0u)
      << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("differs from /tf_static in the bag, which is used"),
            std::string::npos);
  EXPECT_TRUE(near(reported(s.extrinsics), kRemounted.baseFromVertical(), 1e-9));
  // No rig.json and no /tf_static: the default, with a warning naming both.
  const std::string bare = folder("nothing");
  copyBag(*lab_ + "/recording.bag", bare + "/recording.bag", {});
  const auto d = run(bare + "/recording.bag", "nothing", {}, 10.0);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.extrinsics["source"], "seed-003 build default");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0].rfind("recording.bag has no /tf_static chain from laser_horizontal to "
                                "laser_vertical and no rig.json beside it: ",
                                0),
            0u)
      << d.warnings[0];
}

// (c) --rig wins over a wrong /tf_static in the bag and a wrong rig.json beside it. The
// session's vertical scanner is re-mounted (0.12, 0.01, -0.07) m, thVz 2 deg, thVy -88 deg:
// with the build default the floor lands 2 cm high, with --rig where it is (0.25 m below
// the horizontal scan plane).
TEST_F(RoverExtrinsicsTest, RigFlagOverridesTheBagsTfStaticAndRigJson) {
  const auto truth = run(*remounted_ + "/recording.bag", "remounted-tf");
  ASSERT_TRUE(truth.ok);
  EXPECT_EQ(truth.extrinsics["source"], "/tf_static in the bag");
  EXPECT_TRUE(near(reported(truth.extrinsics), kRemounted.baseFromVertical(), 1e-9));
  const std::string dir = folder("remounted-wrong");
  copyBag(*remounted_ + "/recording.bag", dir + "/recording.bag", {tfOf({}), std::nullopt});
  fs::copy_file(*lab_ + "/rig.json", dir + "/rig.json");  // the build's mount: wrong too
  const std::string rig = *remounted_ + "/rig.json";
  const auto forced = run(dir + "/recording.bag", "remounted-rig", rig);
  const auto wrong = run(dir + "/recording.bag", "remounted-wrong");
  ASSERT_TRUE(forced.ok && wrong.ok);
  EXPECT_EQ(forced.extrinsics["source"], "--rig " + rig);
  EXPECT_TRUE(forced.warnings.empty());
  EXPECT_TRUE(near(reported(forced.extrinsics), kRemounted.baseFromVertical(), 1e-9));
  EXPECT_EQ(wrong.extrinsics["source"], "/tf_static in the bag");
  EXPECT_TRUE(near(reported(wrong.extrinsics), sim::roverVerticalExtrinsics(), 1e-9));
  expectSameResult(forced, truth);
  const double floorTruth = -sim::kRoverScannerHeight;
  std::cout << "re-mounted lab: floor at " << floorHeight(forced.cloud) << " m with --rig, "
            << floorHeight(wrong.cloud) << " m with the build's extrinsics (truth " << floorTruth
            << ")\n";
  EXPECT_NEAR(floorHeight(forced.cloud), floorTruth, 0.005);
  EXPECT_GT(std::abs(floorHeight(wrong.cloud) - floorTruth), 0.015);
}

// An explicit rig file is the user's word: missing, malformed or without the scanners'
// frames is a one-sentence error, before the bag is read.
TEST_F(RoverExtrinsicsTest, ExplicitRigErrorsAreOneSentence) {
  SlamConfig c;
  c.profile = "rover-2d";
  c.bagPath = *lab_ + "/recording.bag";
  const std::string dir = folder("explicit");
  writeText(dir + "/foreign.json", R"({"sensors": []})");
  writeText(dir + "/cameras.json", R"({"frames": [{"frame": "camera", "parent": "base_link",
      "parentFromFrame": {"translation": [0, 0, 0], "quaternion": [0, 0, 0, 1]}}]})");
  const std::map<std::string, std::string> expected = {
      {"missing.json", "does not exist"},
      {"foreign.json", "is not a Traverse rig (it has no \"frames\" list; see docs/rig.md)"},
      {"cameras.json",
       "does not give the scanners' extrinsics (no chain of frames joins "
       "laser_horizontal and laser_vertical, the LaserScans' frames)"}};
  for (const auto& [file, what] : expected) {
    c.rigPath = dir + "/" + file;
    auto r = runSlam(c, *root_ + "/explicit-out");
    ASSERT_FALSE(r.ok()) << file;
    EXPECT_EQ(r.error().message, "rig file " + c.rigPath + " " + what);
  }
}

}  // namespace
}  // namespace traverse::slam
