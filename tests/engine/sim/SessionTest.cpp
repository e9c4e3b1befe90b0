// A recorded session on disk: the bag (our reader and Debian's python3-rosbag), the
// ground-truth trajectory, truth.json and the labelled reference cloud.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <unistd.h>

#include "TestData.hpp"
#include "io/bag/BagClouds.hpp"
#include "io/bag/BagInfoFormat.hpp"
#include "io/cloud/CloudFile.hpp"
#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

std::string run(const std::string& command) { return traverse::test::commandOutput(command); }

class SessionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(traverse::test::processScratchDir("SessionTest.lab"));
    std::filesystem::remove_all(*dir_);
    SimulationSettings settings;
    settings.duration = 3.0;
    settings.seed = 11;
    settings.rig = "backpack-vlp16";
    auto r = simulate("lab-13m", *dir_, settings);
    ASSERT_TRUE(r.ok()) << r.error().message;
    report_ = new SimulationReport(*r);
  }
  static void TearDownTestSuite() {
    if (dir_) std::filesystem::remove_all(*dir_);
    delete report_;
    delete dir_;
  }
  static std::string file(const std::string& name) { return *dir_ + "/" + name; }
  static std::string* dir_;
  static SimulationReport* report_;
};

std::string* SessionTest::dir_ = nullptr;
SimulationReport* SessionTest::report_ = nullptr;

TEST_F(SessionTest, ReportsWhatWasRecorded) {
  ASSERT_NE(report_, nullptr);
  EXPECT_EQ(report_->scene, "lab-13m");
  EXPECT_EQ(report_->rig, "backpack-vlp16");
  EXPECT_EQ(report_->images, 2u * 15u);  // two cameras at 5 Hz
  EXPECT_EQ(report_->sweeps, static_cast<std::size_t>(3.0 / 0.0995328));
  EXPECT_EQ(report_->rays, report_->sweeps * 16 * 1800);
  // The lab is closed but glazed: only firings through the windows find nothing.
  EXPECT_LE(report_->points, report_->rays);
  EXPECT_GT(report_->points, report_->rays * 9 / 10);
  EXPECT_NEAR(static_cast<double>(report_->imuMessages), 600, 3);
  EXPECT_GT(report_->referencePoints, 100000u);
  for (const auto& f : report_->files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
}

TEST_F(SessionTest, BagOpensInDebianRosbag) {
  ASSERT_NE(report_, nullptr);
  const std::string script =
      "import rosbag,sys\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "c={}\n"
      "for topic,m,t in b.read_messages():\n"
      "  c[topic]=c.get(topic,0)+1\n"
      "  if topic=='/velodyne_points': last=m\n"
      "print(c.get('/velodyne_points',0),c.get('/imu',0),last.width,"
      "','.join(f.name for f in last.fields),last.header.frame_id)\n";
  std::ofstream(file("count.py")) << script;
  const auto out = run("/usr/bin/python3 " + file("count.py") + " " + file("recording.bag") +
                       " 2>&1");
  std::istringstream in(out);
  std::size_t clouds = 0, imu = 0, width = 0;
  std::string fields, frame;
  in >> clouds >> imu >> width >> fields >> frame;
  EXPECT_EQ(clouds, report_->sweeps) << out;
  EXPECT_EQ(imu, report_->imuMessages) << out;
  EXPECT_LE(width, 16u * 1800u) << out;
  EXPECT_GT(width, 16u * 1800u * 9 / 10) << out;
  EXPECT_EQ(fields, "x,y,z,intensity,ring,time") << out;
  EXPECT_EQ(frame, "velodyne") << out;
}

TEST_F(SessionTest, ImagesJsonMatchesTheBagsCameraFrames) {
  ASSERT_NE(report_, nullptr);
  const std::string script =
      "import rosbag,sys\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "for t in ('/camera/front/image_raw/compressed','/camera/back/image_raw/compressed'):\n"
      "  n=0\n"
      "  for topic,m,_ in b.read_messages(topics=[t]):\n"
      "    n+=1; fmt=m.format; ok=m.data[:2]==b'\\xff\\xd8'\n"
      "  print(n,fmt,ok)\n";
  std::ofstream(file("images.py")) << script;
  const auto out = run("/usr/bin/python3 " + file("images.py") + " " + file("recording.bag") +
                       " 2>&1");
  std::ifstream in(file("images.json"));
  const auto j = nlohmann::json::parse(in);
  std::map<std::string, std::size_t> perTopic;
  for (const auto& f : j["frames"]) {
    ++perTopic[f["topic"].get<std::string>()];
    EXPECT_GE(f["blurLength"].get<double>(), 0.0);
    EXPECT_GT(f["sharpness"].get<double>(), 0.0);
    EXPECT_LE(f["sharpness"].get<double>(), 1.0 + 1e-9);
  }
  std::istringstream lines(out);
  std::size_t front = 0, back = 0;
  std::string fmt1, ok1, fmt2, ok2;
  lines >> front >> fmt1 >> ok1 >> back >> fmt2 >> ok2;
  EXPECT_EQ(front, perTopic["/camera/front/image_raw/compressed"]) << out;
  EXPECT_EQ(back, perTopic["/camera/back/image_raw/compressed"]) << out;
  EXPECT_EQ(front + back, report_->images) << out;
  EXPECT_EQ(fmt1, "jpeg") << out;
  EXPECT_EQ(ok1, "True") << out;  // JPEG SOI marker
  EXPECT_EQ(ok2, "True") << out;
}

TEST_F(SessionTest, BagSummaryIsWhatTraverseInfoPrints) {
  ASSERT_NE(report_, nullptr);
  auto text = describeBag(file("recording.bag"));
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_NE(text->find("sensor_msgs/PointCloud2"), std::string::npos) << *text;
  EXPECT_NE(text->find("sensor_msgs/Imu"), std::string::npos) << *text;
  EXPECT_NE(text->find("/velodyne_points"), std::string::npos) << *text;
  EXPECT_NE(text->find(std::to_string(report_->sweeps) + " msgs"), std::string::npos) << *text;
}

TEST_F(SessionTest, BagCloudsAreTheSimulatedSweeps) {
  ASSERT_NE(report_, nullptr);
  auto clouds = readBagClouds(file("recording.bag"), "/velodyne_points");
  ASSERT_TRUE(clouds.ok()) << clouds.error().message;
  ASSERT_EQ(clouds->size(), report_->sweeps);
  // Re-simulate sweep 5 in memory: same seed, same points.
  auto scene = loadScene("lab-13m");
  SimulationSettings settings;
  settings.duration = 3.0;
  settings.seed = 11;
  settings.rig = "backpack-vlp16";
  auto session = Session::create(*scene, settings);
  ASSERT_TRUE(session.ok());
  const auto sweep = (*session)->sweep(5);
  const auto& fromBag = (*clouds)[5];
  EXPECT_NEAR(fromBag.stamp, sweep.startTime, 1e-6);
  ASSERT_EQ(fromBag.cloud.size(), sweep.cloud.size());
  for (std::size_t i = 0; i < sweep.cloud.size(); i += 997) {
    EXPECT_LT((fromBag.cloud.world(i).cast<float>() - sweep.cloud.positions[i]).norm(), 1e-5);
    EXPECT_EQ(fromBag.cloud.ring[i], sweep.cloud.ring[i]);
    EXPECT_FLOAT_EQ(fromBag.cloud.time[i], sweep.cloud.time[i]);
  }
}

TEST_F(SessionTest, GroundTruthTrajectoryCoversTheRecording) {
  ASSERT_NE(report_, nullptr);
  auto tum = readTum(file("trajectory_gt.tum"));
  ASSERT_TRUE(tum.ok()) << tum.error().message;
  EXPECT_NEAR(tum->endTime() - tum->startTime(), 3.0, 0.01);
  EXPECT_NEAR(static_cast<double>(tum->size()), 601, 1);
  EXPECT_NEAR(tum->poses().front().translation.z(), 2.0, 0.03);
}

TEST_F(SessionTest, TruthJsonListsTheDimensionsWithTheirHeights) {
  ASSERT_NE(report_, nullptr);
  std::ifstream in(file("truth.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scene"], "lab-13m");
  std::set<std::string> names;
  for (const auto& d : j["dimensions"]) {
    names.insert(d["name"].get<std::string>());
    EXPECT_NEAR(d["measured"].get<double>(), d["value"].get<double>(), 0.001) << d["name"];
    EXPECT_TRUE(d.contains("height"));
    EXPECT_EQ(d["from"].size(), 3u);
  }
  for (const char* n : {"length", "width", "height", "left wall length", "pillar displacement"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
}

TEST_F(SessionTest, ReferenceCloudIsLabelledAndDense) {
  ASSERT_NE(report_, nullptr);
  auto cloud = readCloudFile(file("gt_cloud.ply"));
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_TRUE(cloud->has(kLabel));
  EXPECT_EQ(cloud->size(), report_->referencePoints);
  std::set<std::uint16_t> labels(cloud->label.begin(), cloud->label.end());
  for (auto c : {SurfaceClass::Floor, SurfaceClass::Ceiling, SurfaceClass::Wall,
                 SurfaceClass::Pillar, SurfaceClass::Window, SurfaceClass::Furniture}) {
    EXPECT_TRUE(labels.count(static_cast<std::uint16_t>(c))) << surfaceClassName(c);
  }
  // Everything lies inside the lab's shell.
  const auto b = cloud->bounds();
  EXPECT_GT(b.min.x(), -0.21);
  EXPECT_LT(b.max.x(), 13.21);
  EXPECT_GT(b.min.z(), -0.01);
  EXPECT_LT(b.max.z(), 2.31);
}

TEST(SimulateErrorsTest, UnknownSceneRigAndBadSettingsAreClearErrors) {
  const std::string dir = test::scratchDir();
  SimulationSettings settings;
  auto unknown = simulate("mall-200m", dir, settings);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("mall-200m"), std::string::npos);
  settings.rig = "ouster-os1";
  auto rig = simulate("lab-13m", dir, settings);
  ASSERT_FALSE(rig.ok());
  EXPECT_EQ(rig.error().kind, ErrorKind::Unsupported);
  EXPECT_NE(rig.error().message.find("static-pantilt"), std::string::npos);  // lists the rigs
  settings.rig.clear();
  settings.epoch = 2;  // lab-13m has one epoch
  auto epoch = simulate("lab-13m", dir, settings);
  ASSERT_FALSE(epoch.ok());
  EXPECT_EQ(epoch.error().kind, ErrorKind::Invalid);
  EXPECT_NE(epoch.error().message.find("epoch 2"), std::string::npos);
  settings.epoch = 1;
  settings.pantilt.stepDeg = 1.0;
  settings.duration = 100;  // one 1-deg station needs 333.4 s
  auto shortScan = simulate("flat-4-rooms", dir, settings);
  ASSERT_FALSE(shortScan.ok());
  EXPECT_NE(shortScan.error().message.find("--duration"), std::string::npos);
  settings.duration = -1;
  auto bad = simulate("lab-13m", dir, settings);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().kind, ErrorKind::Invalid);
}

}  // namespace
}  // namespace traverse::sim
