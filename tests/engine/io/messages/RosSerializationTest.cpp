// ROS1 serialisation: decoding real bag messages, round trips, and corrupt input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "TestData.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse {
namespace {

using ros::decode;
using ros::encode;

template <class M>
std::vector<M> decodeTopic(const std::string& bag, const std::string& topic) {
  auto reader = BagReader::open(test::realData(bag));
  EXPECT_TRUE(reader.ok());
  std::vector<M> out;
  BagQuery q;
  q.topics = {topic};
  Status s = reader->read(q, [&](const BagMessageView& m) -> Status {
    EXPECT_EQ(m.connection->md5sum, ros::typeInfo<M>().md5sum);
    EXPECT_EQ(m.connection->type, ros::typeInfo<M>().type);
    auto msg = decode<M>(m.data, m.size);
    if (!msg.ok()) return msg.error();
    // Re-encoding gives back the recorded bytes exactly.
    EXPECT_EQ(encode(*msg), std::vector<std::uint8_t>(m.data, m.data + m.size));
    out.push_back(std::move(*msg));
    return {};
  });
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return out;
}

TEST(RosSerialization, PsenscanLaserScanGeometry) {
  auto scans = decodeTopic<msg::LaserScan>("rosbag/psenscan_laserscan_pilz.bag", "/laser_scanner/scan");
  ASSERT_EQ(scans.size(), 522u);
  std::size_t full = 0, last = 0;
  float minAngle = 10, maxAngle = -10, maxFinite = 0;
  for (const auto& s : scans) {
    EXPECT_EQ(s.header.frameId, "laser_1_scan");
    EXPECT_NEAR(s.angleIncrement, 0.1 * M_PI / 180.0, 2e-5);
    EXPECT_FLOAT_EQ(s.rangeMin, 0.05f);
    EXPECT_FLOAT_EQ(s.rangeMax, 40.0f);
    EXPECT_TRUE(s.intensities.empty());
    full += s.ranges.size() == 500;
    last += s.ranges.size() == 250;
    minAngle = std::min(minAngle, s.angleMin);
    maxAngle = std::max(maxAngle, s.angleMin);
    for (float r : s.ranges) {
      if (std::isfinite(r)) maxFinite = std::max(maxFinite, r);
    }
  }
  EXPECT_EQ(full + last, scans.size());
  EXPECT_GT(last, 0u);
  EXPECT_NEAR(minAngle, -2.400, 2e-3);
  EXPECT_NEAR(maxAngle, 1.963, 2e-3);
  EXPECT_GT(maxFinite, 40.0f);  // PROVENANCE: finite ranges up to 59.96 m
  EXPECT_LT(maxFinite, 60.0f);
}

TEST(RosSerialization, StationaryImuReadsGravityOnMinusZ) {
  auto imus = decodeTopic<msg::Imu>("rosbag/imu_stationary_serpent.bag", "/imu");
  ASSERT_EQ(imus.size(), 10u);
  double ax = 0, ay = 0, az = 0, gyro = 0;
  for (const auto& m : imus) {
    EXPECT_EQ(m.header.frameId, "ins");
    ax += m.linearAcceleration.x / 10;
    ay += m.linearAcceleration.y / 10;
    az += m.linearAcceleration.z / 10;
    gyro = std::max({gyro, std::abs(m.angularVelocity.x), std::abs(m.angularVelocity.y),
                     std::abs(m.angularVelocity.z)});
  }
  EXPECT_NEAR(az, -9.77, 0.02);
  EXPECT_NEAR(ax, -0.01, 0.05);
  EXPECT_NEAR(ay, 0.34, 0.05);
  EXPECT_GT(gyro, 0.0);   // real sensor noise, not zeros
  EXPECT_LT(gyro, 0.02);  // ~1e-3 rad/s
  // 100 Hz: stamps 10 ms apart.
  EXPECT_NEAR(imus.back().header.stamp.toSec() - imus.front().header.stamp.toSec(), 0.09, 0.005);
}

msg::VelodyneScan makeScan() {
  msg::VelodyneScan s;
  s.header = {7, {1700000000, 5}, "velodyne"};
  s.packets.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    s.packets[i].stamp = {1700000000, static_cast<std::uint32_t>(i * 1000)};
    for (std::size_t b = 0; b < 1206; ++b) s.packets[i].data[b] = static_cast<std::uint8_t>(b * 7 + i);
  }
  return s;
}

TEST(RosSerialization, RoundTripsEveryType) {
  msg::Odometry o;
  o.header = {1, {10, 20}, "odom"};
  o.childFrameId = "base_link";
  o.position = {1, 2, 3};
  o.orientation = {0, 0, 0.7071, 0.7071};
  o.poseCovariance[35] = 0.5;
  o.linearVelocity = {0.3, 0, 0};
  o.twistCovariance[0] = 0.1;
  auto o2 = decode<msg::Odometry>(encode(o));
  ASSERT_TRUE(o2.ok());
  EXPECT_EQ(o2->childFrameId, "base_link");
  EXPECT_EQ(o2->poseCovariance, o.poseCovariance);
  EXPECT_EQ(o2->orientation.w, o.orientation.w);
  EXPECT_EQ(encode(*o2), encode(o));

  msg::CompressedImage c{{2, {3, 4}, "cam"}, "jpeg", {0xff, 0xd8, 0xff, 0xe0}};
  auto c2 = decode<msg::CompressedImage>(encode(c));
  ASSERT_TRUE(c2.ok());
  EXPECT_EQ(c2->data, c.data);
  EXPECT_EQ(c2->format, "jpeg");

  msg::Image im{{3, {5, 6}, "cam"}, 2, 3, "rgb8", 0, 9, std::vector<std::uint8_t>(18, 42)};
  auto im2 = decode<msg::Image>(encode(im));
  ASSERT_TRUE(im2.ok());
  EXPECT_EQ(im2->data, im.data);
  EXPECT_EQ(im2->encoding, "rgb8");

  msg::TFMessage tf;
  tf.transforms.push_back({{0, {7, 8}, "base_link"}, "laser_vertical", {{0.1, 0, -0.05},
                                                                         {0, -0.7071, 0, 0.7071}}});
  tf.transforms.push_back({{0, {7, 8}, "base_link"}, "laser_horizontal", {}});
  const auto tfBytes = encode(tf);
  // A count, then per transform: seq, stamp, frame_id, child_frame_id, 7 float64.
  EXPECT_EQ(tfBytes.size(), 4u + (4 + 8 + 13 + 18 + 56) + (4 + 8 + 13 + 20 + 56));
  auto tf2 = decode<msg::TFMessage>(tfBytes);
  ASSERT_TRUE(tf2.ok());
  ASSERT_EQ(tf2->transforms.size(), 2u);
  EXPECT_EQ(tf2->transforms[0].header.frameId, "base_link");
  EXPECT_EQ(tf2->transforms[0].childFrameId, "laser_vertical");
  EXPECT_EQ(tf2->transforms[0].transform.rotation.y, -0.7071);
  EXPECT_EQ(tf2->transforms[1].transform.rotation.w, 1.0);
  EXPECT_EQ(encode(*tf2), tfBytes);

  const auto scan = makeScan();
  const auto bytes = encode(scan);
  EXPECT_EQ(bytes.size(), 4 + 8 + 4 + 8 + 4 + 3 * (8 + 1206u));
  auto scan2 = decode<msg::VelodyneScan>(bytes);
  ASSERT_TRUE(scan2.ok());
  ASSERT_EQ(scan2->packets.size(), 3u);
  EXPECT_EQ(scan2->packets[2].data, scan.packets[2].data);
  EXPECT_EQ(scan2->packets[1].stamp, scan.packets[1].stamp);
}

TEST(RosSerialization, CorruptDataGivesErrorsNotCrashes) {
  const auto bytes = encode(makeScan());
  for (std::size_t cut = 0; cut < bytes.size(); cut += 97) {
    auto r = decode<msg::VelodyneScan>(bytes.data(), cut);
    EXPECT_FALSE(r.ok());
  }
  // A huge declared array length must not be trusted.
  msg::LaserScan s;
  s.ranges = {1, 2, 3};
  auto ls = encode(s);
  const std::size_t countPos = 4 + 8 + 4 + 7 * 4;
  ls[countPos + 3] = 0x7f;
  auto bad = decode<msg::LaserScan>(ls);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("sensor_msgs/LaserScan"), std::string::npos);
  // Trailing bytes mean a wrong type.
  auto imuBytes = encode(msg::Imu{});
  imuBytes.push_back(0);
  EXPECT_FALSE(decode<msg::Imu>(imuBytes).ok());
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> junk(rng() % 300);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    (void)decode<msg::PointCloud2>(junk);
    (void)decode<msg::Odometry>(junk);
    (void)decode<msg::Image>(junk);
    (void)decode<msg::TFMessage>(junk);
  }
  // A TFMessage declaring more transforms than its bytes can hold.
  auto tfBytes = encode(msg::TFMessage{{msg::TransformStamped{}}});
  tfBytes[3] = 0x40;
  auto badTf = decode<msg::TFMessage>(tfBytes);
  ASSERT_FALSE(badTf.ok());
  EXPECT_NE(badTf.error().message.find("tf2_msgs/TFMessage"), std::string::npos);
}

TEST(RosSerialization, TypeInfoIsWellFormed) {
  const ros::TypeInfo& pc = ros::typeInfo<msg::PointCloud2>();
  EXPECT_EQ(pc.type, "sensor_msgs/PointCloud2");
  EXPECT_EQ(pc.md5sum.size(), 32u);
  EXPECT_NE(pc.definition.find("MSG: sensor_msgs/PointField"), std::string::npos);
  EXPECT_NE(ros::typeInfo<msg::VelodyneScan>().definition.find("MSG: velodyne_msgs/VelodynePacket"),
            std::string::npos);
  EXPECT_EQ(ros::typeInfo<msg::TFMessage>().md5sum, "94810edda583a504dfda3829e70d7eec");
}

// std_msgs/String as the recorder writes events and the simulator the pan-tilt's lines: the
// text back exactly (with a NUL and non-ASCII bytes inside), and a cut or overlong message
// is an error, not a shorter or longer text.
TEST(RosSerialization, StringRoundTripsAndRejectsBadLengths) {
  const std::string text = std::string("O,12.5,-3\0\xc3\xa9", 12);
  const auto bytes = ros::encodeString(text);
  ASSERT_EQ(bytes.size(), 4 + text.size());
  auto back = ros::decodeString(bytes.data(), bytes.size());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, text);
  auto empty = ros::decodeString(ros::encodeString("").data(), 4);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(*empty, "");
  EXPECT_FALSE(ros::decodeString(bytes.data(), 3).ok());                 // no whole length
  EXPECT_FALSE(ros::decodeString(bytes.data(), bytes.size() - 1).ok());  // cut short
  auto longer = bytes;
  longer.push_back('x');
  auto overlong = ros::decodeString(longer.data(), longer.size());
  ASSERT_FALSE(overlong.ok());
  EXPECT_NE(overlong.error().message.find("std_msgs/String"), std::string::npos);
}

}  // namespace
}  // namespace traverse
