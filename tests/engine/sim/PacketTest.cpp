// Raw VLP-16 packets of the simulator (/velodyne_packets): every simulated firing survives
// encoding and decoding (the pane, its ghosts, people, a covered sensor), and a packets-only
// bag opens in Debian's python3-rosbag with the right message md5 and in `traverse info`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "TestData.hpp"
#include "io/bag/BagInfoFormat.hpp"
#include "sensors/Vlp16Decoder.hpp"
#include "sim/Simulator.hpp"
#include "sim/VelodynePackets.hpp"

namespace traverse::sim {
namespace {

std::unique_ptr<Session> session(const std::string& scene, double duration,
                                 std::vector<LossKind> losses = {}) {
  auto s = loadScene(scene);
  EXPECT_TRUE(s.ok());
  SimulationSettings settings;
  settings.duration = duration;
  settings.seed = 5;
  settings.rig = "backpack-vlp16";
  settings.cameras.enabled = false;
  settings.loss.kinds = std::move(losses);
  auto made = Session::create(*s, settings);
  EXPECT_TRUE(made.ok()) << made.error().message;
  return std::move(made.value());
}

// Decodes sweep k's packets and compares them with the sweep, point by point.
void expectRoundTrip(const Session& s, std::size_t k) {
  const auto sweep = s.sweep(k);
  auto scan = sweepPackets(sweep, s.settings().lidar, "velodyne");
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  ASSERT_EQ(scan->packets.size(), 75u);
  EXPECT_EQ(scan->header.stamp, scan->packets.back().stamp);
  sensors::Vlp16Decoder decoder;
  std::size_t i = 0;
  for (const auto& packet : scan->packets) {
    auto r = decoder.decodePacket(packet.data.data(), packet.data.size());
    ASSERT_TRUE(r.ok()) << r.error().message;
    const double offset = packet.stamp.toSec() - sweep.startTime;
    for (std::size_t j = 0; j < r->size(); ++j, ++i) {
      ASSERT_LT(i, sweep.cloud.size());
      ASSERT_LE((r->xyz[j] - sweep.cloud.positions[i]).norm(), 0.002f) << "point " << i;
      ASSERT_EQ(r->ring[j], sweep.cloud.ring[i]);
      ASSERT_EQ(r->intensity[j], sweep.cloud.intensity[i]);
      ASSERT_NEAR(offset + r->timeOffset[j], sweep.cloud.time[i], 1e-6);
    }
  }
  EXPECT_EQ(i, sweep.cloud.size()) << "sweep " << k;
}

TEST(PacketTest, EveryFiringSurvivesTheRoundTrip) {
  const auto hall = session("hall-glass", 10.0);  // glass, ghosts and people
  for (std::size_t k : {0u, 37u, 80u}) expectRoundTrip(*hall, k);
  const auto covered = session("corridor-55m", 8.0, {LossKind::Occlusion});
  const auto& loss = covered->losses().front();
  const auto inside = static_cast<std::size_t>(
      (loss.time + 1.0 - covered->settings().startTime) / covered->settings().lidar.sweepDuration());
  const auto sweep = covered->sweep(inside);
  std::size_t near = 0;
  for (const auto& p : sweep.cloud.positions) near += p.norm() < 0.55f ? 1 : 0;
  EXPECT_GT(near, 1000u);  // the cover's 0.40-0.50 m returns
  expectRoundTrip(*covered, inside);
}

TEST(PacketTest, PacketsOnlyBagOpensInRosbagAndTraverseInfo) {
  const std::string dir = traverse::test::processScratchDir("PacketTest");
  std::filesystem::remove_all(dir);
  SimulationSettings settings;
  settings.duration = 2.0;
  settings.rig = "backpack-vlp16";
  settings.writeReference = false;
  settings.cameras.enabled = false;
  settings.velodynePoints = false;
  settings.velodynePackets = true;
  auto r = simulate("lab-13m", dir, settings);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->packets, 75u * r->sweeps);
  const std::string script =
      "import rosbag,sys,struct,genpy.dynamic\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "c=[x for x in b._connections.values() if x.topic=='/velodyne_packets'][0]\n"
      "cls=genpy.dynamic.generate_dynamic(c.datatype,c.msg_def)[c.datatype]\n"
      "n=0;ok=True\n"
      "for topic,m,t in b.read_messages():\n"
      "  if topic=='/velodyne_points': ok=False\n"
      "  if topic!='/velodyne_packets': continue\n"
      "  n+=1\n"
      "  for p in m.packets:\n"
      "    d=bytes(p.data)\n"
      "    ok=ok and len(d)==1206 and d[0]==0xff and d[1]==0xee and d[1204]==0x37 and d[1205]==0x22\n"
      "    us=(p.stamp.secs%3600)*1000000+p.stamp.nsecs/1000.0\n"
      "    ok=ok and abs(struct.unpack_from('<I',d,1200)[0]-us)<=1\n"  // 1 us ticks
      "print(n,len(m.packets),c.datatype,c.md5sum,cls._md5sum,ok)\n";
  std::ofstream(dir + "/check.py") << script;
  const auto out = test::commandOutput("/usr/bin/python3 " + dir + "/check.py " + dir +
                                       "/recording.bag 2>&1");
  std::istringstream in(out);
  std::size_t scans = 0, packets = 0;
  std::string type, md5, genpyMd5, ok;
  in >> scans >> packets >> type >> md5 >> genpyMd5 >> ok;
  EXPECT_EQ(scans, r->sweeps) << out;
  EXPECT_EQ(packets, 75u) << out;
  EXPECT_EQ(type, "velodyne_msgs/VelodyneScan") << out;
  EXPECT_EQ(md5, "50804fc9533a0e579e6322c04ae70566") << out;
  EXPECT_EQ(genpyMd5, md5) << out;  // the definition in the bag hashes to the md5 it claims
  EXPECT_EQ(ok, "True") << out;
  auto info = describeBag(dir + "/recording.bag");
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_NE(info->find("velodyne_msgs/VelodyneScan [50804fc9533a0e579e6322c04ae70566]"),
            std::string::npos)
      << *info;
  EXPECT_NE(info->find("/velodyne_packets"), std::string::npos) << *info;
  EXPECT_EQ(info->find("/velodyne_points"), std::string::npos) << *info;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace traverse::sim
