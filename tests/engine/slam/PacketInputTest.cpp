// backpack-vlp16 on raw velodyne_msgs/VelodyneScan packets (issue 4 item 5): the simulated
// walk recorded as packets decodes into the very sweeps its PointCloud2 recording holds, and
// the SLAM on the packets alone tracks it as well as on the PointCloud2 sweeps.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "core/Trajectory.hpp"
#include "io/bag/BagReader.hpp"
#include "sim/Simulator.hpp"
#include "slam/Evaluation.hpp"
#include "slam/PacketSweeps.hpp"
#include "slam/Slam.hpp"
#include "TestData.hpp"

namespace traverse::slam {
namespace {

namespace fs = std::filesystem;

sim::SimulationSettings walk(bool points, bool packets) {
  sim::SimulationSettings s;
  s.duration = 20.0;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.writeReference = false;
  s.cameras.enabled = false;
  s.velodynePoints = points;
  s.velodynePackets = packets;
  return s;
}

// Every sweep of `topic`, by stamp.
std::map<double, SweepMessage> sweepsOf(const std::string& bagPath, const std::string& topic) {
  std::map<double, SweepMessage> out;
  auto bag = BagReader::open(bagPath);
  EXPECT_TRUE(bag.ok());
  if (!bag.ok()) return out;
  BagQuery q;
  q.topics = {topic};
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    auto s = decodeSweepMessage(m);
    if (!s) return s.error();
    out[s->stamp] = std::move(*s);
    return {};
  });
  EXPECT_TRUE(st.ok()) << st.error().message;
  return out;
}

double ateOf(const std::string& bag, const std::string& topic, const std::string& out,
             const Trajectory& truth, std::size_t& poses) {
  SlamConfig c;
  c.bagPath = bag;
  c.topic = topic;
  auto r = runSlam(c, out);
  EXPECT_TRUE(r.ok()) << r.error().message;
  if (!r.ok()) return 1e9;
  EXPECT_FALSE(r->report.lostTrack);
  poses = r->trajectory.size();
  auto ate = absoluteTrajectoryError(r->trajectory, truth);
  EXPECT_TRUE(ate.ok());
  return ate.ok() ? ate->rmse : 1e9;
}

TEST(PacketInput, PacketsDecodeToThePointCloud2SweepsAndTrackAsWell) {
  const std::string dir = test::scratchDir() + "/slam-packets";
  fs::remove_all(dir);
  auto both = sim::simulate("corridor-55m", dir + "/both", walk(true, true));
  ASSERT_TRUE(both.ok()) << both.error().message;
  EXPECT_EQ(both->packets, both->sweeps * 75);  // 1800 firing sequences in packets of 24
  const std::string bag = dir + "/both/recording.bag";

  // The decoded packets are the PointCloud2 sweeps of the same time, point for point.
  const auto clouds = sweepsOf(bag, "/velodyne_points");
  const auto packets = sweepsOf(bag, "/velodyne_packets");
  ASSERT_EQ(clouds.size(), both->sweeps);
  ASSERT_EQ(packets.size(), clouds.size());
  double worst = 0, worstTime = 0;
  std::size_t points = 0;
  auto c = clouds.begin();
  for (auto p = packets.begin(); p != packets.end(); ++p, ++c) {
    ASSERT_NEAR(p->first, c->first, 1e-6);  // the sweep's first firing
    const PointCloud &a = p->second.cloud, &b = c->second.cloud;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      worst = std::max(worst, static_cast<double>((a.positions[i] - b.positions[i]).norm()));
      worstTime = std::max(worstTime, static_cast<double>(std::abs(a.time[i] - b.time[i])));
      ASSERT_EQ(a.ring[i], b.ring[i]);
      ASSERT_EQ(a.intensity[i], b.intensity[i]);
    }
    points += a.size();
  }
  std::cout << points << " points: decoded packets within " << worst * 1000 << " mm and "
            << worstTime * 1e6 << " us of the PointCloud2 sweeps\n";
  EXPECT_LE(worst, 0.002);      // the packets' 2 mm distance unit
  EXPECT_LE(worstTime, 2e-6);   // the packets' 1 us device timestamps

  // The SLAM on a packets-only recording of the same walk finds the packets topic itself
  // and tracks within 1 cm of the PointCloud2 run's error.
  auto only = sim::simulate("corridor-55m", dir + "/packets", walk(false, true));
  ASSERT_TRUE(only.ok()) << only.error().message;
  auto truth = readTum(dir + "/both/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok());
  std::size_t cloudPoses = 0, packetPoses = 0;
  const double cloudAte = ateOf(bag, "/velodyne_points", dir + "/out-points", *truth, cloudPoses);
  const double packetAte =
      ateOf(dir + "/packets/recording.bag", "", dir + "/out-packets", *truth, packetPoses);
  std::cout << "corridor-55m 20 s: ATE RMSE " << cloudAte << " m from PointCloud2, "
            << packetAte << " m from the packets alone\n";
  EXPECT_EQ(packetPoses, cloudPoses);
  EXPECT_LE(std::abs(packetAte - cloudAte), 0.01);
  EXPECT_LE(packetAte, 0.05);

  // A packets topic named explicitly is read too; another type is refused by name.
  SlamConfig wrong;
  wrong.bagPath = bag;
  wrong.topic = "/imu";
  auto refused = runSlam(wrong, dir + "/out-wrong");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("VelodyneScan"), std::string::npos);
}

}  // namespace
}  // namespace traverse::slam
