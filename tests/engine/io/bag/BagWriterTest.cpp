// BagWriter -> BagReader round trips with realistic sensor traffic, and crash safety.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "BagTestUtil.hpp"
#include "TestData.hpp"
#include "io/bag/BagClouds.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse {
namespace {

struct Session {
  std::vector<test::StoredMessage> messages;  // in write order
};

// A VLP-16-like sweep in a 10 x 6 m room: 30k points with range noise.
PointCloud roomSweep(std::mt19937& rng, int frame) {
  std::normal_distribution<float> noise(0.f, 0.01f);
  PointCloud c;
  c.setFields(kIntensity | kRing | kTime);
  const int columns = 1875;
  for (int col = 0; col < columns; ++col) {
    const float az = 2.f * static_cast<float>(M_PI) * col / columns + 0.01f * frame;
    for (int ring = 0; ring < 16; ++ring) {
      const float el = (-15.f + 2.f * ring) * static_cast<float>(M_PI) / 180.f;
      const float dx = std::cos(az), dy = std::sin(az);
      const float r = std::min(std::abs(5.f / (dx == 0 ? 1e-6f : dx)),
                               std::abs(3.f / (dy == 0 ? 1e-6f : dy))) + noise(rng);
      c.positions.emplace_back(r * dx * std::cos(el), r * dy * std::cos(el), r * std::sin(el));
      c.intensity.push_back(static_cast<float>(rng() % 100));
      c.ring.push_back(static_cast<std::uint16_t>(ring));
      c.time.push_back(0.1f * col / columns);
    }
  }
  return c;
}

// `seconds` of recording: clouds at 10 Hz, IMU at 100 Hz, images at 5 Hz, velodyne scans at 10 Hz.
Session writeSession(const std::string& path, BagCompression compression, int seconds) {
  auto writer = BagWriter::open(path, {compression});
  EXPECT_TRUE(writer.ok());
  auto add = [&](const std::string& topic, const ros::TypeInfo& t) {
    return writer->addConnection(topic, t.type, t.md5sum, t.definition, "/traverse_test");
  };
  const auto cloudId = add("/velodyne_points", ros::typeInfo<msg::PointCloud2>());
  const auto imuId = add("/imu", ros::typeInfo<msg::Imu>());
  const auto imageId = add("/camera/image_raw", ros::typeInfo<msg::Image>());
  const auto scanId = add("/velodyne_packets", ros::typeInfo<msg::VelodyneScan>());
  std::mt19937 rng(42);
  Session s;
  const std::vector<std::string> topics = {"/velodyne_points", "/imu", "/camera/image_raw",
                                           "/velodyne_packets"};
  auto put = [&](std::uint32_t id, msg::Time t, std::vector<std::uint8_t> bytes) {
    ASSERT_TRUE(writer->write(id, t, bytes).ok());
    s.messages.push_back({topics[id], t.toNsec(), std::move(bytes)});
  };
  const std::uint64_t t0 = 1700000000ull * 1000000000ull;
  for (int tick = 0; tick < seconds * 100; ++tick) {  // 10 ms ticks
    const msg::Time t = msg::Time::fromNsec(t0 + tick * 10'000'000ull);
    msg::Imu imu;
    imu.header = {static_cast<std::uint32_t>(tick), t, "imu"};
    imu.linearAcceleration = {0.01 * (rng() % 10), 0.0, -9.81};
    put(imuId, t, ros::encode(imu));
    if (tick % 10 == 0) {
      put(cloudId, t, ros::encode(ros::toPointCloud2(roomSweep(rng, tick), {0, t, "velodyne"})));
      msg::VelodyneScan scan;
      scan.header = {0, t, "velodyne"};
      scan.packets.resize(76);
      for (auto& p : scan.packets) {
        p.stamp = t;
        for (auto& b : p.data) b = static_cast<std::uint8_t>(rng() % 64);
      }
      put(scanId, t, ros::encode(scan));
    }
    if (tick % 20 == 0) {
      msg::Image img{{0, t, "camera"}, 240, 320, "rgb8", 0, 960, {}};
      img.data.resize(240 * 960);
      for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>((i / 3 + tick) % 251);
      put(imageId, t, ros::encode(img));
    }
  }
  EXPECT_TRUE(writer->close().ok());
  // Readers order equal times by connection (as rosbag): ids follow `topics`.
  auto rank = [&](const std::string& t) { return std::find(topics.begin(), topics.end(), t); };
  std::stable_sort(s.messages.begin(), s.messages.end(), [&](const auto& a, const auto& b) {
    return a.timeNs != b.timeNs ? a.timeNs < b.timeNs : rank(a.topic) < rank(b.topic);
  });
  return s;
}

class BagRoundTrip : public ::testing::TestWithParam<BagCompression> {};

TEST_P(BagRoundTrip, EveryMessageComesBackInOrder) {
  const std::string path = test::scratchDir() + "/session.bag";
  // bz2 (level 9, as rosbag) compresses ~2 MB/s here, so its session is shorter.
  const int seconds = GetParam() == BagCompression::Bz2 ? 2 : 10;
  const Session s = writeSession(path, GetParam(), seconds);
  auto reader = BagReader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  const BagInfo& info = reader->info();
  EXPECT_TRUE(info.indexed);
  EXPECT_TRUE(info.warnings.empty());
  EXPECT_EQ(info.messages, s.messages.size());
  EXPECT_EQ(info.messages, seconds * (100u + 10u + 10u + 5u));
  // Chunks close at 768 KiB or 1 s: ~7 MB/s of traffic gives ~9 chunks per second.
  EXPECT_GT(info.chunks, seconds * 5u);
  const auto back = test::readAll(*reader);
  ASSERT_EQ(back.size(), s.messages.size());
  EXPECT_TRUE(back == s.messages);
  // Decoded contents survive too.
  BagQuery q;
  q.topics = {"/velodyne_points"};
  std::size_t clouds = 0;
  ASSERT_TRUE(reader->read(q, [&](const BagMessageView& m) -> Status {
    auto pc = ros::decode<msg::PointCloud2>(m.data, m.size);
    if (!pc.ok()) return pc.error();
    auto cloud = ros::toPointCloud(*pc);
    if (!cloud.ok()) return cloud.error();
    EXPECT_EQ(cloud->size(), 30000u);
    ++clouds;
    return {};
  }).ok());
  EXPECT_EQ(clouds, seconds * 10u);
  if (GetParam() != BagCompression::None) {
    ASSERT_EQ(info.compression.size(), 1u);
    EXPECT_LT(info.compression[0].compressedBytes, info.compression[0].uncompressedBytes);
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, BagRoundTrip,
                         ::testing::Values(BagCompression::None, BagCompression::Bz2,
                                           BagCompression::Lz4));

TEST(BagWriter, KilledRecorderLosesAtMostTheOpenChunk) {
  const std::string dir = test::scratchDir();
  auto writer = BagWriter::open(dir + "/live.bag", {BagCompression::Lz4});
  ASSERT_TRUE(writer.ok());
  const auto& t = ros::typeInfo<msg::Imu>();
  const auto id = writer->addConnection("/imu", t.type, t.md5sum, t.definition);
  const std::uint64_t t0 = 1600000000ull * 1000000000ull;
  for (int i = 0; i < 1000; ++i) {  // 5 s at 200 Hz
    msg::Imu imu;
    imu.header.stamp = msg::Time::fromNsec(t0 + i * 5'000'000ull);
    ASSERT_TRUE(writer->write(id, imu.header.stamp, ros::encode(imu)).ok());
  }
  // "Kill": copy what is on disk now, while the writer is still open.
  test::writeBytes(dir + "/killed.bag", test::fileBytes(dir + "/live.bag"));
  auto reader = BagReader::open(dir + "/killed.bag");
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_FALSE(reader->info().indexed);
  ASSERT_FALSE(reader->info().warnings.empty());
  const auto got = test::readAll(*reader);
  EXPECT_GE(got.size(), 1000u - 200u);  // at most ~1 s lost
  EXPECT_LT(got.size(), 1000u);
  EXPECT_EQ(got.front().timeNs, t0);
  ASSERT_TRUE(writer->close().ok());
}

// flush() puts the open chunk on disk at once (the recorder calls it on a wall-clock timer):
// a quiet topic's messages are readable before the chunk would have filled or spanned 1 s.
TEST(BagWriter, FlushPutsTheOpenChunkOnDisk) {
  const std::string dir = test::scratchDir();
  auto writer = BagWriter::open(dir + "/live.bag");
  ASSERT_TRUE(writer.ok());
  const auto& t = ros::typeInfo<msg::Imu>();
  const auto id = writer->addConnection("/imu", t.type, t.md5sum, t.definition);
  const std::uint64_t t0 = 1600000000ull * 1000000000ull;
  for (int i = 0; i < 3; ++i) {
    msg::Imu imu;
    imu.header.stamp = msg::Time::fromNsec(t0 + i * 5'000'000ull);
    ASSERT_TRUE(writer->write(id, imu.header.stamp, ros::encode(imu)).ok());
  }
  auto count = [&] {
    test::writeBytes(dir + "/copy.bag", test::fileBytes(dir + "/live.bag"));
    auto reader = BagReader::open(dir + "/copy.bag");
    return reader.ok() ? test::readAll(*reader).size() : 0u;
  };
  EXPECT_EQ(count(), 0u);  // still in the open chunk
  ASSERT_TRUE(writer->flush().ok());
  EXPECT_EQ(count(), 3u);
  ASSERT_TRUE(writer->flush().ok());  // nothing open: no empty chunk
  ASSERT_TRUE(writer->close().ok());
  auto reader = BagReader::open(dir + "/live.bag");
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ(reader->info().chunks, 1u);
}

}  // namespace
}  // namespace traverse

namespace traverse {
namespace {

TEST(BagClouds, ReadsPointCloud2TopicsWithStampsAndFrames) {
  const std::string path = test::scratchDir() + "/clouds.bag";
  {
    auto w = BagWriter::open(path, {BagCompression::Lz4});
    ASSERT_TRUE(w.ok());
    const auto& pc = ros::typeInfo<msg::PointCloud2>();
    const auto& imu = ros::typeInfo<msg::Imu>();
    const auto front = w->addConnection("/front/points", pc.type, pc.md5sum, pc.definition);
    const auto rear = w->addConnection("/rear/points", pc.type, pc.md5sum, pc.definition);
    const auto imuId = w->addConnection("/imu", imu.type, imu.md5sum, imu.definition);
    std::mt19937 rng(1);
    for (int k = 0; k < 6; ++k) {
      const msg::Time t{1700000000u + k, 0};
      const PointCloud c = roomSweep(rng, k);
      ASSERT_TRUE(w->write(front, t, ros::encode(ros::toPointCloud2(c, {0, t, "front"}))).ok());
      ASSERT_TRUE(w->write(rear, t, ros::encode(ros::toPointCloud2(c, {0, t, "rear"}))).ok());
      ASSERT_TRUE(w->write(imuId, t, ros::encode(msg::Imu{})).ok());
    }
    ASSERT_TRUE(w->close().ok());
  }
  auto all = readBagClouds(path);
  ASSERT_TRUE(all.ok()) << all.error().message;
  ASSERT_EQ(all->size(), 12u);
  EXPECT_EQ((*all)[0].topic, "/front/points");
  EXPECT_EQ((*all)[1].frameId, "rear");
  EXPECT_EQ((*all)[11].stamp, 1700000005.0);
  EXPECT_EQ((*all)[3].cloud.size(), 30000u);
  EXPECT_TRUE((*all)[3].cloud.has(kRing));
  auto rear = readBagClouds(path, "/rear/points", 2);
  ASSERT_TRUE(rear.ok());
  ASSERT_EQ(rear->size(), 2u);
  EXPECT_EQ((*rear)[1].topic, "/rear/points");
  auto none = readBagClouds(path, "/imu");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no sensor_msgs/PointCloud2"), std::string::npos);
}

}  // namespace
}  // namespace traverse
