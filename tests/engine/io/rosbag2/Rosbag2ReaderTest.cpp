// Rosbag2Reader and describeRosbag2 on nebula's real ROS 2 bags (sqlite3 + CDR).
#include "io/rosbag2/Rosbag2Reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TestData.hpp"
#include "io/rosbag2/CdrMessages.hpp"
#include "io/rosbag2/Rosbag2Info.hpp"

namespace traverse::rosbag2 {
namespace {

const std::string kVlp16 = "velodyne/nebula_vlp16_dual_rosbag2";
const std::string kVlp32 = "velodyne/nebula_vlp32c_rosbag2";

TEST(Rosbag2Reader, ReadsTheVlp16BagFolderAndItsDb3) {
  for (const std::string& path :
       {test::realData(kVlp16), test::realData(kVlp16 + "/1673400471837873222_0.db3"),
        test::realData(kVlp16 + "/metadata.yaml")}) {
    auto bag = Rosbag2Reader::open(path);
    ASSERT_TRUE(bag.ok()) << bag.error().message;
    const auto& s = bag->summary();
    ASSERT_EQ(s.topics.size(), 1u);
    EXPECT_EQ(s.topics[0].name, "/velodyne_packets");
    EXPECT_EQ(s.topics[0].type, "velodyne_msgs/msg/VelodyneScan");
    EXPECT_EQ(s.topics[0].serializationFormat, "cdr");
    EXPECT_EQ(s.topics[0].messageCount, 4u);
    EXPECT_EQ(s.messageCount, 4u);
    EXPECT_EQ(s.startNs, 1673400471837873222);
    EXPECT_EQ(s.endNs - s.startNs, 300143486);  // metadata.yaml's duration
    EXPECT_EQ(s.bagSize, 761856u);
    auto msgs = bag->readTopic("/velodyne_packets");
    ASSERT_TRUE(msgs.ok());
    ASSERT_EQ(msgs->size(), 4u);
    const std::size_t want[4] = {151, 151, 151, 150};
    for (std::size_t i = 0; i < 4; ++i) {
      auto scan = decodeVelodyneScan((*msgs)[i].data.data(), (*msgs)[i].data.size());
      ASSERT_TRUE(scan.ok()) << scan.error().message;
      EXPECT_EQ(scan->packets.size(), want[i]);
      EXPECT_EQ(scan->header.frameId, "velodyne");
      // Every packet is a dual-return VLP-16 packet (factory bytes 0x39 0x22).
      for (const auto& p : scan->packets) {
        ASSERT_EQ(p.data[1204], 0x39);
        ASSERT_EQ(p.data[1205], 0x22);
        ASSERT_EQ(p.data[0], 0xFF);
        ASSERT_EQ(p.data[1], 0xEE);
      }
      // Packet stamps rise and lie within the 0.1 s before the message's header stamp + 0.1 s.
      for (std::size_t k = 1; k < scan->packets.size(); ++k) {
        EXPECT_GT(scan->packets[k].stamp.toNsec(), scan->packets[k - 1].stamp.toNsec());
      }
      EXPECT_NEAR(scan->packets.front().stamp.toSec(), scan->header.stamp.toSec(), 0.11);
    }
    EXPECT_EQ(msgs->back().timestampNs, 1673400472138016708);  // the ground truth's name
  }
}

TEST(Rosbag2Reader, ReadsTheVlp32cBag) {
  auto bag = Rosbag2Reader::open(test::realData(kVlp32));
  ASSERT_TRUE(bag.ok()) << bag.error().message;
  ASSERT_EQ(bag->summary().topics.size(), 1u);
  EXPECT_EQ(bag->summary().topics[0].name, "/sensing/lidar/front/velodyne_packets");
  EXPECT_EQ(bag->summary().messageCount, 5u);
  std::size_t packets = 0;
  Status st = bag->forEachMessage({}, [&](const BagMessage& m) -> Status {
    auto scan = decodeVelodyneScan(m.data.data(), m.data.size());
    if (!scan) return scan.error();
    packets += scan->packets.size();
    for (const auto& p : scan->packets) {
      if (p.data[1205] != 0x28 || p.data[1204] != 0x37) return Error::format("not a VLP-32C");
    }
    return {};
  });
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_NEAR(static_cast<double>(packets), 5 * 76.0, 5.0);
}

TEST(Rosbag2Reader, SinkErrorsStopTheRead) {
  auto bag = Rosbag2Reader::open(test::realData(kVlp16));
  ASSERT_TRUE(bag.ok());
  int seen = 0;
  Status st = bag->forEachMessage({}, [&](const BagMessage&) -> Status {
    return ++seen == 2 ? Status(Error::cancelled()) : Status();
  });
  EXPECT_EQ(st.error().kind, ErrorKind::Cancelled);
  EXPECT_EQ(seen, 2);
  auto none = bag->readTopic("/nothing");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST(Rosbag2Reader, RejectsWhatIsNotABag) {
  EXPECT_EQ(Rosbag2Reader::open("/nonexistent/bag").error().kind, ErrorKind::Io);
  const std::string dir = test::scratchDir();
  const std::string junk = dir + "/junk.db3";
  {
    std::ofstream f(junk, std::ios::binary);
    f << "this is not an sqlite database at all, just text";
  }
  auto r = Rosbag2Reader::open(junk);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("junk.db3"), std::string::npos) << r.error().message;
  std::filesystem::create_directories(dir + "/empty");
  EXPECT_EQ(Rosbag2Reader::open(dir + "/empty").error().kind, ErrorKind::Format);
  std::filesystem::create_directories(dir + "/zstd");
  std::filesystem::copy_file(test::realData(kVlp16 + "/1673400471837873222_0.db3"),
                             dir + "/zstd/1673400471837873222_0.db3");
  {
    std::ofstream f(dir + "/zstd/metadata.yaml");
    f << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
         "  compression_format: zstd\n  compression_mode: FILE\n  relative_file_paths:\n"
         "    - 1673400471837873222_0.db3\n";
  }
  EXPECT_EQ(Rosbag2Reader::open(dir + "/zstd").error().kind, ErrorKind::Unsupported);
  // A truncated copy of a real bag (a third of the .db3): sqlite finds it malformed, so the
  // open is refused with a sentence that names the file, and nothing is half-read.
  {
    std::ifstream in(test::realData(kVlp16 + "/1673400471837873222_0.db3"), std::ios::binary);
    std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(dir + "/cut.db3", std::ios::binary);
    out.write(b.data(), static_cast<std::streamsize>(b.size() / 3));
  }
  auto cut = Rosbag2Reader::open(dir + "/cut.db3");
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().message.find("cut.db3"), std::string::npos) << cut.error().message;
  EXPECT_NE(cut.error().message.find("malformed"), std::string::npos) << cut.error().message;
}

TEST(Rosbag2Info, LooksLikeRos2BagInfo) {
  auto text = describeRosbag2(test::realData(kVlp16));
  ASSERT_TRUE(text.ok()) << text.error().message;
  for (const char* want :
       {"Files:             1673400471837873222_0.db3", "Bag size:          744.0 KiB",
        "Storage id:        sqlite3", "Duration:          0.300143486s",
        "Start:             Jan 11 2023 01:27:51.837873222 UTC (1673400471.837873222)",
        "End:               Jan 11 2023 01:27:52.138016708 UTC (1673400472.138016708)",
        "Messages:          4",
        "Topic information: Topic: /velodyne_packets | Type: velodyne_msgs/msg/VelodyneScan | "
        "Count: 4 | Serialization Format: cdr"}) {
    EXPECT_NE(text->find(want), std::string::npos) << want << "\n" << *text;
  }
  auto v32 = describeRosbag2(test::realData(kVlp32));
  ASSERT_TRUE(v32.ok());
  EXPECT_NE(v32->find("Topic: /sensing/lidar/front/velodyne_packets | Type: "
                      "velodyne_msgs/msg/VelodyneScan | Count: 5"),
            std::string::npos)
      << *v32;
}

}  // namespace
}  // namespace traverse::rosbag2
