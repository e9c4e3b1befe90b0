// PointCloud2 <-> PointCloud: velodyne layout round trip, other drivers' layouts, bad layouts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse {
namespace {

PointCloud sweep(std::size_t n) {
  PointCloud c;
  c.setFields(kIntensity | kRing | kTime);
  for (std::size_t i = 0; i < n; ++i) {
    const float a = static_cast<float>(i) * 0.01f;
    c.positions.emplace_back(10 * std::cos(a), 10 * std::sin(a), 0.1f * static_cast<float>(i % 16));
    c.intensity.push_back(static_cast<float>(i % 256));
    c.ring.push_back(static_cast<std::uint16_t>(i % 16));
    c.time.push_back(static_cast<float>(i) * 1e-5f);
  }
  return c;
}

TEST(PointCloudConversion, VelodyneLayoutRoundTrip) {
  const PointCloud c = sweep(1000);
  const msg::PointCloud2 m = ros::toPointCloud2(c, {1, {100, 0}, "velodyne"});
  ASSERT_EQ(m.fields.size(), 6u);
  EXPECT_EQ(m.fields[3].name, "intensity");
  EXPECT_EQ(m.fields[4].name, "ring");
  EXPECT_EQ(m.fields[4].offset, 16u);
  EXPECT_EQ(m.fields[5].offset, 18u);
  EXPECT_EQ(m.pointStep, 22u);
  EXPECT_EQ(m.data.size(), 22000u);
  auto bytes = ros::encode(m);
  auto m2 = ros::decode<msg::PointCloud2>(bytes);
  ASSERT_TRUE(m2.ok());
  auto c2 = ros::toPointCloud(*m2);
  ASSERT_TRUE(c2.ok());
  ASSERT_EQ(c2->size(), 1000u);
  EXPECT_EQ(c2->positions, c.positions);
  EXPECT_EQ(c2->intensity, c.intensity);
  EXPECT_EQ(c2->ring, c.ring);
  EXPECT_EQ(c2->time, c.time);
}

template <class T>
void put(std::vector<std::uint8_t>& d, std::size_t at, T v, bool bigEndian) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (bigEndian) std::reverse(b, b + sizeof(T));
  std::memcpy(d.data() + at, b, sizeof(T));
}

// An Ouster-like organised cloud: float64 xyz, uint16 intensity, uint8 ring, uint32 `t`,
// padded rows, NaN holes, optionally big-endian.
msg::PointCloud2 ousterLike(bool bigEndian) {
  msg::PointCloud2 m;
  m.height = 2;
  m.width = 3;
  m.pointStep = 40;
  m.rowStep = 3 * 40 + 8;
  m.isBigendian = bigEndian;
  m.isDense = false;
  m.fields = {{"x", 0, msg::kFloat64, 1}, {"y", 8, msg::kFloat64, 1}, {"z", 16, msg::kFloat64, 1},
              {"intensity", 24, msg::kUint16, 1}, {"t", 28, msg::kUint32, 1},
              {"ring", 32, msg::kUint8, 1}};
  m.data.assign(m.rowStep * 2, 0);
  for (std::uint32_t r = 0; r < 2; ++r) {
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::size_t p = r * m.rowStep + c * m.pointStep;
      const double x = (r == 1 && c == 1) ? std::nan("") : 1.0 + c;
      put(m.data, p, x, bigEndian);
      put(m.data, p + 8, 2.0 * r, bigEndian);
      put(m.data, p + 16, -0.5, bigEndian);
      put<std::uint16_t>(m.data, p + 24, static_cast<std::uint16_t>(100 + c), bigEndian);
      put<std::uint32_t>(m.data, p + 28, 50000u * c, bigEndian);
      m.data[p + 32] = static_cast<std::uint8_t>(r);
    }
  }
  return m;
}

TEST(PointCloudConversion, ReadsOtherLayoutsAndSkipsNaN) {
  for (bool be : {false, true}) {
    auto c = ros::toPointCloud(ousterLike(be));
    ASSERT_TRUE(c.ok()) << c.error().message;
    ASSERT_EQ(c->size(), 5u);  // one NaN hole dropped
    EXPECT_EQ(c->positions[4], Eigen::Vector3f(3, 2, -0.5f));
    EXPECT_EQ(c->intensity[2], 102.0f);
    EXPECT_EQ(c->ring[3], 1u);
    EXPECT_FLOAT_EQ(c->time[1], 50e-6f);  // `t` in ns -> s
  }
}

TEST(PointCloudConversion, RejectsInconsistentLayouts) {
  auto m = ousterLike(false);
  m.data.resize(m.rowStep + 3 * 40 - 1);  // the last row needs no padding
  EXPECT_FALSE(ros::toPointCloud(m).ok());
  m = ousterLike(false);
  m.fields[1].offset = 39;  // float64 would run past point_step
  EXPECT_FALSE(ros::toPointCloud(m).ok());
  m = ousterLike(false);
  m.fields.erase(m.fields.begin() + 2);
  auto r = ros::toPointCloud(m);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("'z'"), std::string::npos);
  m = ousterLike(false);
  m.rowStep = 10;
  EXPECT_FALSE(ros::toPointCloud(m).ok());
}

TEST(PointCloudConversion, LargeCoordinatesMoveTheOrigin) {
  PointCloud c;
  c.origin = {500000.0, 4000000.0, 100.0};
  c.positions = {{0.001f, 0.002f, 0.0f}};
  // float32 PointCloud2 loses the millimetres at 4e6 m; the reader still sets an origin near it.
  auto back = ros::toPointCloud(ros::toPointCloud2(c, {}));
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(back->world(0).y(), 4000000.0, 0.5);
  EXPECT_GT(back->origin.norm(), 1e6);
}

}  // namespace
}  // namespace traverse
