// BagReader on the real bags: compressions agree, counts, ordering, topic/time queries.
#include <gtest/gtest.h>

#include <map>

#include "BagTestUtil.hpp"
#include "TestData.hpp"

namespace traverse {
namespace {

using test::readAll;
using test::realData;

TEST(BagReader, TurtlesimCompressionsGiveIdenticalMessages) {
  std::vector<std::vector<test::StoredMessage>> all;
  for (const char* name : {"turtlesim_uncompressed_rosbagjs.bag", "turtlesim_bz2_rosbagjs.bag",
                           "turtlesim_lz4_rosbagjs.bag"}) {
    auto reader = BagReader::open(realData(std::string("rosbag/") + name));
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    EXPECT_TRUE(reader->info().indexed);
    EXPECT_TRUE(reader->info().warnings.empty());
    EXPECT_EQ(reader->info().messages, 8647u);
    EXPECT_EQ(reader->info().chunks, 1u);
    all.push_back(readAll(*reader));
    ASSERT_EQ(all.back().size(), 8647u) << name;
  }
  EXPECT_TRUE(all[0] == all[1]);
  EXPECT_TRUE(all[0] == all[2]);
  // Time order, and ~21.7 s span (PROVENANCE).
  for (std::size_t i = 1; i < all[0].size(); ++i) ASSERT_LE(all[0][i - 1].timeNs, all[0][i].timeNs);
  EXPECT_NEAR((all[0].back().timeNs - all[0].front().timeNs) * 1e-9, 21.7, 0.05);
}

TEST(BagReader, TurtlesimConnectionsAndTopics) {
  auto plain = BagReader::open(realData("rosbag/turtlesim_uncompressed_rosbagjs.bag"));
  auto lz4 = BagReader::open(realData("rosbag/turtlesim_lz4_rosbagjs.bag"));
  ASSERT_TRUE(plain.ok() && lz4.ok());
  EXPECT_EQ(plain->connections().size(), 12u);
  EXPECT_EQ(lz4->connections().size(), 9u);
  std::map<std::string, BagTopicInfo> topics;
  for (const auto& t : plain->info().topics) topics[t.topic] = t;
  ASSERT_EQ(topics.size(), 9u);
  EXPECT_EQ(topics["/rosout"].connections, 3u);
  EXPECT_EQ(topics["/tf"].connections, 2u);
  EXPECT_EQ(topics["/tf"].type, "tf/tfMessage");
  EXPECT_EQ(topics["/tf_static"].type, "tf2_msgs/TFMessage");
  std::uint64_t sum = 0;
  for (const auto& [n, t] : topics) sum += t.messages;
  EXPECT_EQ(sum, 8647u);
  auto bz2Reader = BagReader::open(realData("rosbag/turtlesim_bz2_rosbagjs.bag"));
  ASSERT_TRUE(bz2Reader.ok());
  const BagInfo& bz2 = bz2Reader->info();
  ASSERT_EQ(bz2.compression.size(), 1u);
  EXPECT_EQ(bz2.compression[0].compression, "bz2");
  EXPECT_LT(bz2.compression[0].compressedBytes, bz2.compression[0].uncompressedBytes);
}

TEST(BagReader, TopicAndTimeQueries) {
  auto reader = BagReader::open(realData("rosbag/turtlesim_lz4_rosbagjs.bag"));
  ASSERT_TRUE(reader.ok());
  const auto all = readAll(*reader);
  const std::uint64_t mid = all[all.size() / 2].timeNs;
  BagQuery q;
  q.topics = {"/turtle1/pose", "/tf"};
  q.start = msg::Time::fromNsec(mid);
  q.end = msg::Time::fromNsec(mid + 3'000'000'000ull);
  const auto some = readAll(*reader, q);
  std::size_t expected = 0;
  for (const auto& m : all) {
    expected += (m.topic == "/turtle1/pose" || m.topic == "/tf") && m.timeNs >= mid &&
                m.timeNs <= mid + 3'000'000'000ull;
  }
  EXPECT_GT(expected, 100u);
  EXPECT_EQ(some.size(), expected);
  EXPECT_EQ(reader->count(q), expected);
  EXPECT_TRUE(test::isSubsequence(some, all));
}

TEST(BagReader, CallbackErrorStopsReading) {
  auto reader = BagReader::open(realData("rosbag/psenscan_laserscan_pilz.bag"));
  ASSERT_TRUE(reader.ok());
  int n = 0;
  Status s = reader->read({}, [&](const BagMessageView&) -> Status {
    return ++n == 5 ? Status(Error::invalid("enough")) : Status{};
  });
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "enough");
  EXPECT_EQ(n, 5);
}

TEST(BagReader, RejectsNonBagsClearly) {
  auto missing = BagReader::open("/nonexistent/x.bag");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
  auto pcap = BagReader::open(realData("velodyne/vlp16_gps_mrpt.pcap"));
  ASSERT_FALSE(pcap.ok());
  EXPECT_NE(pcap.error().message.find("not a ROS bag"), std::string::npos);
  std::vector<std::uint8_t> v12{'#', 'R', 'O', 'S', 'B', 'A', 'G', ' ', 'V', '1', '.', '2', '\n'};
  auto old = BagReader::openMemory(v12, "old.bag");
  ASSERT_FALSE(old.ok());
  EXPECT_EQ(old.error().kind, ErrorKind::Unsupported);
}

}  // namespace
}  // namespace traverse
