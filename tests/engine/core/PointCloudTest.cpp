#include <gtest/gtest.h>

#include "core/PointCloud.hpp"

namespace traverse {
namespace {

PointCloud ringCloud(std::size_t n, double originX) {
  PointCloud c;
  c.origin = {originX, 0, 0};
  c.setFields(kIntensity | kRing);
  for (std::size_t i = 0; i < n; ++i) {
    c.positions.emplace_back(static_cast<float>(i), 1.0f, 2.0f);
    c.intensity.push_back(static_cast<float>(i % 256));
    c.ring.push_back(static_cast<std::uint16_t>(i % 16));
  }
  return c;
}

TEST(PointCloud, FieldPresenceFollowsLength) {
  PointCloud c = ringCloud(100, 0);
  EXPECT_EQ(c.fields(), static_cast<std::uint32_t>(kIntensity | kRing));
  EXPECT_TRUE(c.has(kRing));
  EXPECT_FALSE(c.has(kTime));
  EXPECT_TRUE(c.validate().ok());
  c.ring.pop_back();
  const Status st = c.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("ring"), std::string::npos);
}

TEST(PointCloud, AppendReexpressesOffsetsAndZeroFillsMissingFields) {
  PointCloud a = ringCloud(10, 1000.0);
  PointCloud b;
  b.origin = {1010.0, 0, 0};
  b.positions.emplace_back(0.5f, 0, 0);
  b.time.push_back(0.25f);
  a.append(b);
  ASSERT_EQ(a.size(), 11u);
  EXPECT_NEAR(a.world(10).x(), 1010.5, 1e-6);
  EXPECT_EQ(a.intensity.size(), 11u);
  EXPECT_EQ(a.intensity[10], 0.0f);
  ASSERT_EQ(a.time.size(), 11u);
  EXPECT_EQ(a.time[0], 0.0f);
  EXPECT_EQ(a.time[10], 0.25f);
  EXPECT_TRUE(a.validate().ok());
}

TEST(PointCloud, BoundsAreInWorldCoordinates) {
  PointCloud c = ringCloud(5, 500000.0);  // e.g. a UTM easting
  const Bounds b = c.bounds();
  EXPECT_DOUBLE_EQ(b.min.x(), 500000.0);
  EXPECT_DOUBLE_EQ(b.max.x(), 500004.0);
  EXPECT_DOUBLE_EQ(b.max.z(), 2.0);
  EXPECT_TRUE(PointCloud{}.bounds().empty());
}

TEST(PointCloud, PushFromTakesFieldsOfTheFirstPointThenKeepsItsOwn) {
  const PointCloud src = ringCloud(3, 0);
  PointCloud dst;
  dst.pushFrom(src, 2);
  dst.pushFrom(src, 1);
  EXPECT_EQ(dst.fields(), src.fields());
  EXPECT_EQ(dst.ring[0], 2);
  EXPECT_EQ(dst.intensity[1], 1.0f);
  PointCloud plain;
  plain.positions.emplace_back(0, 0, 0);
  dst.pushFrom(plain, 0);
  EXPECT_TRUE(dst.validate().ok());
  EXPECT_EQ(dst.ring.back(), 0);
}

TEST(PointCloud, ResizeAndSetFields) {
  PointCloud c = ringCloud(4, 0);
  c.resize(8);
  EXPECT_EQ(c.intensity.size(), 8u);
  c.setFields(kTime);
  EXPECT_EQ(c.fields(), static_cast<std::uint32_t>(kTime));
  EXPECT_EQ(c.time.size(), 8u);
  c.clear();
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.fields(), 0u);
}

}  // namespace
}  // namespace traverse
