// The recording reader on the real files of every kind: a VeloView pcap (its packets cut
// into sweeps at the azimuth wrap, counted against the raw capture), nebula's rosbag2 sqlite3
// bag, rosbag2's MCAP bag folder and its split MCAP files without metadata.yaml; and bad
// input refused in one sentence.
#include "io/recording/Recording.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../../sensors/RawPcap.hpp"
#include "TestData.hpp"
#include "io/recording/RecordingClouds.hpp"
#include "io/recording/RecordingInfoFormat.hpp"

namespace traverse {
namespace {

TEST(Recording, CutsARealPcapIntoSweepsAtTheAzimuthWrap) {
  const std::string path = test::realData("velodyne/vlp16_gps_mrpt.pcap");
  auto r = Recording::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& info = (*r)->info();
  EXPECT_EQ(info.kind, RecordingKind::Pcap);
  EXPECT_EQ(info.positionPackets, 57u);  // PROVENANCE.md
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].topic, "/velodyne_packets");
  EXPECT_EQ(info.topics[0].type, "velodyne_msgs/VelodyneScan");
  EXPECT_NEAR(info.duration(), 0.388, 0.01);
  // Independently from the raw bytes: data packets, and where the first block's azimuth wraps.
  std::size_t packets = 0, sweeps = 0;
  int last = -1;
  std::vector<std::size_t> sizes;
  for (const auto& d : test::rawDatagrams(path)) {
    if (d.port != 2368 || d.payload.size() != 1206) continue;
    const int azimuth = d.payload[2] | d.payload[3] << 8;
    if (last < 0 || azimuth < last) {
      ++sweeps;
      sizes.push_back(0);
    }
    ++sizes.back();
    last = azimuth;
    ++packets;
  }
  EXPECT_EQ(packets, 293u);
  EXPECT_EQ(info.topics[0].messages, sweeps);
  std::vector<std::size_t> got;
  auto st = (*r)->read({}, [&](const RecordingMessage& m) -> Status {
    auto scan = decodeVelodyneScan(m);
    if (!scan) return scan.error();
    got.push_back(scan->packets.size());
    EXPECT_EQ(scan->header.stamp.toSec(), m.time);  // the last packet's stamp, as the driver
    return {};
  });
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_EQ(got, sizes);
  EXPECT_GE(sweeps, 4u);  // about 4 revolutions
}

TEST(Recording, ReadsNebulasRosbag2SqliteBagAsBefore) {
  auto r = Recording::open(test::realData("velodyne/nebula_vlp16_dual_rosbag2"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ((*r)->info().kind, RecordingKind::Rosbag2Sqlite);
  const auto* t = (*r)->topic("/velodyne_packets");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->type, "velodyne_msgs/VelodyneScan");  // ROS 1 spelling
  EXPECT_EQ(t->messages, 4u);
  std::vector<std::size_t> packets;
  ASSERT_TRUE((*r)->read({"/velodyne_packets"}, [&](const RecordingMessage& m) -> Status {
                  EXPECT_EQ(m.encoding, MessageEncoding::Cdr);
                  auto scan = decodeVelodyneScan(m);
                  if (!scan) return scan.error();
                  packets.push_back(scan->packets.size());
                  return {};
                }).ok());
  EXPECT_EQ(packets, (std::vector<std::size_t>{151, 151, 151, 150}));
}

TEST(Recording, ReadsRosbag2sMcapFolderAndItsSplitFiles) {
  auto talker = Recording::open(test::realData("rosbag2_mcap/talker"));
  ASSERT_TRUE(talker.ok()) << talker.error().message;
  EXPECT_EQ((*talker)->info().kind, RecordingKind::Rosbag2Mcap);
  ASSERT_NE((*talker)->topic("/topic"), nullptr);
  EXPECT_EQ((*talker)->topic("/topic")->type, "std_msgs/String");
  EXPECT_EQ((*talker)->topic("/topic")->messages, 10u);
  EXPECT_EQ((*talker)->count({"/topic", "/rosout"}), 20u);
  EXPECT_NEAR((*talker)->info().duration(), 4.53, 0.01);

  // No metadata.yaml: the folder's .mcap files in name order make one recording.
  auto split = Recording::open(test::realData("rosbag2_mcap/split_no_metadata"));
  ASSERT_TRUE(split.ok()) << split.error().message;
  EXPECT_EQ((*split)->info().kind, RecordingKind::Rosbag2Mcap);
  const auto* chatter = (*split)->topic("/chatter");
  ASSERT_NE(chatter, nullptr);
  std::size_t n = 0;
  double last = 0;
  ASSERT_TRUE((*split)->read({"/chatter"}, [&](const RecordingMessage& m) -> Status {
                  EXPECT_GE(m.time, last);
                  last = m.time;
                  ++n;
                  return {};
                }).ok());
  EXPECT_EQ(n, chatter->messages);
  EXPECT_GT(n, 0u);

  auto text = describeMcap(test::realData("rosbag2_mcap/talker"));
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_NE(text->find("Topic: /topic | Type: std_msgs/msg/String | Count: 10 | "
                       "Serialization Format: cdr"), std::string::npos) << *text;
  EXPECT_NE(text->find("Chunks:            1 (zstd)"), std::string::npos) << *text;
  EXPECT_NE(text->find("Index:             summary and message indexes"), std::string::npos);
}

TEST(Recording, CloudsForTheWindowFromPcapAndRosbag2Packets) {
  // nebula's dual-return capture: 4 scans, the last of which its decoder made 14,831 points
  // of (PROVENANCE.md); ours keeps both returns as well.
  auto sqlite = readRecordingClouds(test::realData("velodyne/nebula_vlp16_dual_rosbag2"));
  ASSERT_TRUE(sqlite.ok()) << sqlite.error().message;
  ASSERT_EQ(sqlite->size(), 4u);
  EXPECT_NEAR(static_cast<double>(sqlite->back().cloud.size()), 14831.0, 14831.0 * 0.05);
  EXPECT_EQ(sqlite->back().topic, "/velodyne_packets");
  auto pcap = readRecordingClouds(test::realData("velodyne/vlp16_gps_mrpt.pcap"), 2);
  ASSERT_TRUE(pcap.ok()) << pcap.error().message;
  ASSERT_EQ(pcap->size(), 2u);  // the limit
  for (const auto& c : *pcap) {
    EXPECT_GT(c.cloud.size(), 100u);
    EXPECT_TRUE(c.cloud.has(kRing));
  }
  auto none = readRecordingClouds(test::realData("rosbag2_mcap/talker"));
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message,
            "talker holds no sensor_msgs/PointCloud2 or velodyne_msgs/VelodyneScan messages");
}

TEST(Recording, RefusesWhatIsNoRecordingInOneSentence) {
  const std::string dir = test::scratchDir();
  std::filesystem::create_directories(dir + "/empty");
  auto empty = Recording::open(dir + "/empty");
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().message,
            "empty: is a folder with no metadata.yaml, .db3 or .mcap file (not a ROS 2 bag)");
  std::ofstream(dir + "/notes.txt") << "hello";
  auto text = Recording::open(dir + "/notes.txt");
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error().message,
            "notes.txt: is not a recording (a ROS 1 bag, a ROS 2 bag folder, a .db3, an .mcap "
            "or a pcap capture)");
  auto missing = Recording::open(dir + "/none.bag");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
}

}  // namespace
}  // namespace traverse
