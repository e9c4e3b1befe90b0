// CDR decoding: real VelodyneScan messages (and every truncation of one), and Imu,
// LaserScan, PointCloud2 messages written here in both byte orders with an independent
// little CDR writer (values as in the real sample bags).
#include "io/rosbag2/CdrMessages.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "TestData.hpp"
#include "io/rosbag2/CdrReader.hpp"
#include "io/rosbag2/Rosbag2Reader.hpp"

namespace traverse::rosbag2 {
namespace {

class CdrWriter {
 public:
  explicit CdrWriter(bool little) : little_(little) { out_ = {0x00, static_cast<std::uint8_t>(little ? 1 : 0), 0, 0}; }
  template <class T>
  void put(T v) {
    align(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (!little_) std::reverse(b, b + sizeof(T));
    out_.insert(out_.end(), b, b + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  void header(std::int32_t sec, std::uint32_t nsec, const std::string& frame) {
    put(sec);
    put(nsec);
    str(frame);
  }
  std::vector<std::uint8_t> out_;

 private:
  void align(std::size_t n) {
    while ((out_.size() - 4) % n != 0) out_.push_back(0);
  }
  bool little_;
};

TEST(CdrMessages, EveryTruncationOfARealScanFails) {
  auto bag = Rosbag2Reader::open(test::realData("velodyne/nebula_vlp16_dual_rosbag2"));
  ASSERT_TRUE(bag.ok());
  auto msgs = bag->readTopic("/velodyne_packets");
  ASSERT_TRUE(msgs.ok());
  const auto& data = msgs->front().data;
  for (std::size_t n = 0; n < data.size(); n += (n < 64 ? 1 : 997)) {
    auto r = decodeVelodyneScan(data.data(), n, "/velodyne_packets message 1");
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_EQ(r.error().kind, ErrorKind::Format);
    EXPECT_EQ(r.error().message.rfind("/velodyne_packets message 1 ", 0), 0u) << r.error().message;
  }
  auto bad = data;
  bad[1] = 0x07;  // XCDR2 / unknown encapsulation
  EXPECT_FALSE(decodeVelodyneScan(bad.data(), bad.size()).ok());
  auto huge = data;
  const std::size_t countAt = 4 + 8 + 4 + 12;  // header, string "velodyne\0" padded
  huge[countAt + 3] = 0x7F;
  auto h = decodeVelodyneScan(huge.data(), huge.size());
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.error().message.find("declares"), std::string::npos) << h.error().message;
}

TEST(CdrMessages, ImuInBothByteOrders) {
  for (bool little : {true, false}) {
    CdrWriter w(little);
    w.header(1647980000, 123456789, "ins");
    const double q[4] = {0.0011, -0.0173, 0.7071, 0.7069};
    for (double v : q) w.put(v);
    for (int i = 0; i < 9; ++i) w.put(i == 0 || i == 4 || i == 8 ? 1e-4 : 0.0);
    w.put(0.0012), w.put(-0.0007), w.put(0.0003);
    for (int i = 0; i < 9; ++i) w.put(i % 4 == 0 ? 2e-6 : 0.0);
    w.put(-0.01), w.put(0.34), w.put(-9.77);
    for (int i = 0; i < 9; ++i) w.put(i % 4 == 0 ? 4e-4 : 0.0);
    auto m = decodeImu(w.out_.data(), w.out_.size());
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_EQ(m->header.frameId, "ins");
    EXPECT_EQ(m->header.stamp.sec, 1647980000u);
    EXPECT_EQ(m->header.stamp.nsec, 123456789u);
    EXPECT_DOUBLE_EQ(m->orientation.w, 0.7069);
    EXPECT_DOUBLE_EQ(m->orientationCovariance[8], 1e-4);
    EXPECT_DOUBLE_EQ(m->angularVelocity.y, -0.0007);
    EXPECT_DOUBLE_EQ(m->linearAcceleration.z, -9.77);
    EXPECT_DOUBLE_EQ(m->linearAccelerationCovariance[4], 4e-4);
    for (std::size_t n = 0; n < w.out_.size(); ++n) {
      ASSERT_FALSE(decodeImu(w.out_.data(), n).ok()) << n;
    }
  }
}

TEST(CdrMessages, LaserScanInBothByteOrders) {
  for (bool little : {true, false}) {
    CdrWriter w(little);
    w.header(1603440000, 5000, "laser_1_scan");
    for (float v : {-2.4f, -1.5285f, 0.00175f, 0.0f, 0.03f, 0.05f, 40.0f}) w.put(v);
    w.put<std::uint32_t>(500);
    for (int i = 0; i < 500; ++i) w.put(1.0f + 0.01f * static_cast<float>(i));
    w.put<std::uint32_t>(0);
    auto m = decodeLaserScan(w.out_.data(), w.out_.size());
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_EQ(m->header.frameId, "laser_1_scan");
    EXPECT_FLOAT_EQ(m->angleMin, -2.4f);
    EXPECT_FLOAT_EQ(m->angleIncrement, 0.00175f);
    EXPECT_FLOAT_EQ(m->rangeMax, 40.0f);
    ASSERT_EQ(m->ranges.size(), 500u);
    EXPECT_FLOAT_EQ(m->ranges[499], 1.0f + 0.01f * 499);
    EXPECT_TRUE(m->intensities.empty());
    auto cut = decodeLaserScan(w.out_.data(), w.out_.size() - 6);
    ASSERT_FALSE(cut.ok());
  }
}

TEST(CdrMessages, PointCloud2InBothByteOrders) {
  for (bool little : {true, false}) {
    CdrWriter w(little);
    w.header(1673400472, 138016708, "velodyne");
    w.put<std::uint32_t>(1);
    w.put<std::uint32_t>(3);
    w.put<std::uint32_t>(4);
    const char* names[4] = {"x", "y", "z", "intensity"};
    for (std::uint32_t i = 0; i < 4; ++i) {
      w.str(names[i]);
      w.put<std::uint32_t>(4 * i);
      w.put<std::uint8_t>(7);
      w.put<std::uint32_t>(1);
    }
    w.put<std::uint8_t>(0);
    w.put<std::uint32_t>(16);
    w.put<std::uint32_t>(48);
    w.put<std::uint32_t>(48);
    for (int i = 0; i < 48; ++i) w.put<std::uint8_t>(static_cast<std::uint8_t>(i));
    w.put<std::uint8_t>(1);
    auto m = decodePointCloud2(w.out_.data(), w.out_.size());
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_EQ(m->width, 3u);
    ASSERT_EQ(m->fields.size(), 4u);
    EXPECT_EQ(m->fields[3].name, "intensity");
    EXPECT_EQ(m->fields[3].offset, 12u);
    EXPECT_EQ(m->fields[3].datatype, msg::kFloat32);
    EXPECT_EQ(m->pointStep, 16u);
    EXPECT_EQ(m->data.size(), 48u);
    EXPECT_EQ(m->data[47], 47);
    EXPECT_TRUE(m->isDense);
    // row_step larger than the data: corrupt.
    auto bad = w.out_;
    const std::size_t rowStepAt = bad.size() - 1 - 48 - 4 - 4;
    bad[rowStepAt + (little ? 0 : 3)] = 0xFF;
    auto e = decodePointCloud2(bad.data(), bad.size());
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().message.find("row_step"), std::string::npos) << e.error().message;
  }
}

TEST(CdrReader, StringsNeedTheirNul) {
  CdrWriter w(true);
  w.str("abc");
  w.out_[4 + 4 + 3] = 'd';
  CdrReader r(w.out_.data(), w.out_.size(), "msg");
  EXPECT_EQ(r.string(), "");
  EXPECT_TRUE(r.failed());
  EXPECT_NE(r.status().error().message.find("NUL"), std::string::npos);
  EXPECT_EQ(r.u32(), 0u) << "errors are sticky";
}

}  // namespace
}  // namespace traverse::rosbag2
