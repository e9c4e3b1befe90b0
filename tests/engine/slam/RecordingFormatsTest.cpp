// backpack-vlp16 on the same simulated walk recorded four ways (issue 17): a ROS 1 bag, a
// ROS 2 bag folder with sqlite3 storage, an MCAP file and a VeloView pcap of the raw packets.
// The three bags hold the same messages (CDR instead of ROS 1 serialisation) and give the
// same trajectory; the pcap has no IMU, and its trajectory's distance from the bag's and from
// the truth is measured and bounded.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "SimSessions.hpp"
#include "TestData.hpp"
#include "core/Trajectory.hpp"
#include "io/recording/Recording.hpp"
#include "io/recording/RecordingExport.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"

namespace traverse::slam {
namespace {

namespace fs = std::filesystem;

sim::SimulationSettings packetWalk() {
  sim::SimulationSettings s;
  s.duration = 25.0;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.writeReference = false;
  s.cameras.enabled = false;
  s.velodynePoints = false;  // raw packets, as a pcap holds them
  s.velodynePackets = true;
  return s;
}

struct SlamRun {
  Trajectory trajectory;
  SlamReport report;
};

SlamRun slamOn(const std::string& recording, const std::string& out, bool imu = true) {
  SlamConfig c;
  c.bagPath = recording;
  c.useImu = imu;
  c.removeReflections = false;  // the trajectory is what is compared
  auto r = runSlam(c, out);
  EXPECT_TRUE(r.ok()) << recording << ": " << r.error().message;
  if (!r.ok()) return {};
  return {r->trajectory, r->report};
}

// The largest distance between the poses of two trajectories of the same sweeps [m].
double worstGap(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_NEAR(a[i].time, b[i].time, 2e-6);
    worst = std::max(worst, (a[i].translation - b[i].translation).norm());
  }
  return worst;
}

TEST(RecordingFormats, TheSameWalkAsBagSqliteMcapAndPcapGivesTheSameTrajectory) {
  const std::string session = test::simulatedSession("corridor-55m", packetWalk());
  const std::string bag = session + "/recording.bag";
  const std::string dir = test::scratchDir();
  const std::string sqlite = dir + "/walk_rosbag2", mcapFile = dir + "/walk.mcap",
                    pcap = dir + "/walk.pcap";
  for (const auto& [format, path] : std::vector<std::pair<std::string, std::string>>{
           {"rosbag2", sqlite}, {"mcap", mcapFile}, {"pcap", pcap}}) {
    ExportSettings s;
    s.format = format;
    auto r = exportRecording(bag, path, s);
    ASSERT_TRUE(r.ok()) << format << ": " << r.error().message;
  }

  // Each opens as its kind with the same sweep topic and message count.
  auto ros1 = Recording::open(bag);
  ASSERT_TRUE(ros1.ok());
  const auto* packets = (*ros1)->topic("/velodyne_packets");
  ASSERT_NE(packets, nullptr);
  const std::pair<std::string, RecordingKind> kinds[] = {{bag, RecordingKind::RosBag1},
                                                         {sqlite, RecordingKind::Rosbag2Sqlite},
                                                         {mcapFile, RecordingKind::Mcap},
                                                         {pcap, RecordingKind::Pcap}};
  for (const auto& [path, kind] : kinds) {
    auto r = Recording::open(path);
    ASSERT_TRUE(r.ok()) << path << ": " << r.error().message;
    EXPECT_EQ((*r)->info().kind, kind) << path;
    const auto* t = (*r)->topic("/velodyne_packets");
    ASSERT_NE(t, nullptr) << path;
    EXPECT_EQ(t->type, "velodyne_msgs/VelodyneScan");
    EXPECT_EQ(t->messages, packets->messages) << path;  // the pcap's sweeps cut at the wrap
    EXPECT_EQ((*r)->topic("/imu") != nullptr, kind != RecordingKind::Pcap) << path;
  }

  auto truth = readTum(session + "/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok());
  const SlamRun a = slamOn(bag, dir + "/out-bag");
  const SlamRun b = slamOn(sqlite, dir + "/out-sqlite");
  const SlamRun c = slamOn(mcapFile, dir + "/out-mcap");
  const SlamRun d = slamOn(pcap, dir + "/out-pcap");
  ASSERT_GT(a.trajectory.size(), 200u);
  EXPECT_EQ(a.report.recordingKind, "ROS 1 bag");
  EXPECT_EQ(b.report.recordingKind, "ROS 2 bag (sqlite3)");
  EXPECT_EQ(c.report.recordingKind, "MCAP file");
  EXPECT_EQ(d.report.recordingKind, "pcap capture");
  EXPECT_FALSE(a.report.imuTopic.empty());
  EXPECT_EQ(b.report.imuTopic, a.report.imuTopic);
  EXPECT_EQ(c.report.imuTopic, a.report.imuTopic);
  EXPECT_TRUE(d.report.imuTopic.empty());
  bool warned = false;
  for (const auto& w : d.report.warnings) warned |= w.find("holds no IMU") != std::string::npos;
  EXPECT_TRUE(warned) << "the pcap run's report says it had no IMU";

  const double sqliteGap = worstGap(a.trajectory, b.trajectory);
  const double mcapGap = worstGap(a.trajectory, c.trajectory);
  EXPECT_LE(sqliteGap, 0.001);
  EXPECT_LE(mcapGap, 0.001);

  // The pcap holds one sweep more (its first: a bag records a scan when it ends, so the
  // first scan's stamp falls before the bag's start and the bag path drops it), hence a map
  // frame placed one sweep earlier: it is compared after a rigid alignment, by time. The same
  // bag with its IMU ignored tells what the pcap's difference owes to the missing IMU.
  const SlamRun e = slamOn(bag, dir + "/out-bag-noimu", false);
  EXPECT_EQ(d.trajectory.size(), a.trajectory.size() + 1);
  auto pcapVsBag = absoluteTrajectoryError(d.trajectory, a.trajectory);
  auto pcapVsNoImu = absoluteTrajectoryError(d.trajectory, e.trajectory);
  auto ateBag = absoluteTrajectoryError(a.trajectory, *truth);
  auto ateNoImu = absoluteTrajectoryError(e.trajectory, *truth);
  auto atePcap = absoluteTrajectoryError(d.trajectory, *truth);
  ASSERT_TRUE(pcapVsBag.ok() && pcapVsNoImu.ok() && ateBag.ok() && ateNoImu.ok() && atePcap.ok());
  std::cout << "corridor-55m 25 s packets: sqlite3 within " << sqliteGap * 1000 << " mm, MCAP "
            << mcapGap * 1000 << " mm of the ROS 1 bag's trajectory (" << a.trajectory.size()
            << " poses); pcap (no IMU, " << d.trajectory.size() << " poses) aligned to the bag's: RMSE "
            << pcapVsBag->rmse * 1000 << " mm, max " << pcapVsBag->max * 1000
            << " mm; to the bag's without IMU: RMSE " << pcapVsNoImu->rmse * 1000 << " mm, max "
            << pcapVsNoImu->max * 1000 << " mm; ATE RMSE bag " << ateBag->rmse * 100
            << " cm, bag without IMU " << ateNoImu->rmse * 100 << " cm, pcap "
            << atePcap->rmse * 100 << " cm; losses flagged: bag " << a.report.losses.size()
            << ", bag without IMU " << e.report.losses.size() << ", pcap "
            << d.report.losses.size() << "\n";
  EXPECT_FALSE(a.report.lostTrack);
  EXPECT_LE(ateBag->rmse, 0.03);  // measured 1.38 cm
  // Measured here: the pcap's trajectory 27.9 mm RMSE (max 117 mm) from the bag's after
  // alignment, ATE 3.0 cm against the truth's 1.4 cm with the IMU, one acceleration spike
  // flagged at 17.7 s (no loss detection asked). Without the IMU the result is sensitive to
  // tiny input changes along the corridor's degenerate stretch: the same bag with its IMU
  // ignored measured 11.7 cm ATE (112 mm RMSE from the pcap's). The bounds hold both, with
  // margin: 20 cm.
  EXPECT_LE(pcapVsBag->rmse, 0.20);
  EXPECT_LE(atePcap->rmse, 0.20);
  EXPECT_LE(ateNoImu->rmse, 0.20);
}

}  // namespace
}  // namespace traverse::slam
