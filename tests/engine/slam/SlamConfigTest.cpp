// SlamConfig: validation messages and the JSON a run is saved with.
#include <gtest/gtest.h>

#include "slam/SlamConfig.hpp"

namespace traverse::slam {
namespace {

TEST(SlamConfig, DefaultsAreValid) { EXPECT_TRUE(SlamConfig{}.validate().ok()); }

TEST(SlamConfig, BadValuesNameTheField) {
  SlamConfig c;
  c.maxSpeed = -1;
  auto st = c.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("maxSpeed"), std::string::npos) << st.error().message;
  c = SlamConfig{};
  c.intervals = {{5, 2}};
  st = c.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("5:2"), std::string::npos) << st.error().message;
  c.intervals = {{0, 10}, {5, 20}};
  EXPECT_FALSE(c.validate().ok());
  c = SlamConfig{};
  c.profile = "drone";
  st = c.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("drone"), std::string::npos);
  c = SlamConfig{};
  c.minRange = 70;
  EXPECT_FALSE(c.validate().ok());
}

TEST(SlamConfig, JsonRoundTripKeepsEveryField) {
  SlamConfig c;
  c.processName = "office";
  c.bagPath = "/data/ofi_vacia.bag";
  c.rigPath = "/data/rover rig.json";
  c.intervals = {{1.5, 20}, {25, 40}};
  c.skipFirstInterval = true;
  c.fixedInterval = 10;
  c.lossDetection = true;
  c.coarseStride = 3;
  c.maxSpeed = 2.5;
  auto back = slamConfigFromJson(toJson(c));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(toJson(*back), toJson(c));
  EXPECT_EQ(back->intervals.size(), 2u);
  EXPECT_EQ(back->coarseStride, 3);
  EXPECT_TRUE(back->lossDetection);
  EXPECT_EQ(back->rigPath, "/data/rover rig.json");
  EXPECT_EQ(slamConfigFromJson(R"({"rigPath": 3})").error().message,
            "SLAM configuration key 'rigPath' has the wrong type");
}

TEST(SlamConfig, JsonErrorsAreClear) {
  auto r = slamConfigFromJson("{\"maxSpeed\": \"fast\"}");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("maxSpeed"), std::string::npos);
  r = slamConfigFromJson("{\"maxSped\": 3}");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("maxSped"), std::string::npos);
  EXPECT_FALSE(slamConfigFromJson("[1,2]").ok());
  EXPECT_FALSE(slamConfigFromJson("{\"intervals\": [{\"from\": 1}]}").ok());
  EXPECT_TRUE(slamConfigFromJson("{}").ok());
}

TEST(SlamConfig, IntervalsParseFromTheCommandLineForm) {
  auto i = parseInterval("12.5:30");
  ASSERT_TRUE(i.ok());
  EXPECT_DOUBLE_EQ(i->from, 12.5);
  EXPECT_DOUBLE_EQ(i->to, 30);
  EXPECT_FALSE(parseInterval("30:12").ok());
  EXPECT_FALSE(parseInterval("abc").ok());
  EXPECT_FALSE(parseInterval("1:2x").ok());
}

}  // namespace
}  // namespace traverse::slam
