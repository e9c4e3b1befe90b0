// formatBagInfo layout (the exact comparison with python3-rosbag is in tests/interop).
#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>

#include "TestData.hpp"
#include "io/bag/BagInfoFormat.hpp"

namespace traverse {
namespace {

class BagInfoText : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("TZ", "UTC", 1);
    tzset();
  }
};

TEST_F(BagInfoText, RealBagSummary) {
  auto text = describeBag(test::realData("rosbag/imu_stationary_serpent.bag"));
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("version:     2.0\n"), std::string::npos) << *text;
  EXPECT_NE(text->find("duration:    0.1s\n"), std::string::npos) << *text;
  EXPECT_NE(text->find("start:       Mar 22 2022 04:44:22.09 (1647924262.09)\n"), std::string::npos);
  EXPECT_NE(text->find("messages:    10\n"), std::string::npos);
  EXPECT_NE(text->find("compression: none [1/1 chunks]\n"), std::string::npos);
  EXPECT_NE(text->find("types:       sensor_msgs/Imu [6a62c6daae103f4ff57a132d6f95cec2]\n"),
            std::string::npos);
  EXPECT_NE(text->find("topics:      /imu   10 msgs @ 98.7 Hz : sensor_msgs/Imu"), std::string::npos);
}

TEST_F(BagInfoText, LongDurationsAndSingleMessages) {
  BagInfo info;
  info.path = "x.bag";
  info.start = {1396285676, 400000000};
  info.end = {1396285676 + 65, 400000000};
  info.sizeBytes = 3 * 1024 * 1024;
  info.messages = 1;
  info.chunks = 1;
  info.compression = {{"none", 1, 100, 100}};
  info.types = {{"a/B", "0123"}};
  info.topics = {{"/t", "a/B", 1, 1, 0.0}};
  const std::string s = formatBagInfo(info);
  EXPECT_NE(s.find("duration:    1:05s (65s)\n"), std::string::npos) << s;
  EXPECT_NE(s.find("start:       Mar 31 2014 17:07:56.40 (1396285676.40)\n"), std::string::npos) << s;
  EXPECT_NE(s.find("size:        3.0 MB\n"), std::string::npos);
  EXPECT_NE(s.find("topics:      /t   1 msg     : a/B"), std::string::npos) << s;
  info.end = {1396285676 + 3725, 0};
  EXPECT_NE(formatBagInfo(info).find("duration:    1hr 2:04s (3724s)\n"), std::string::npos)
      << formatBagInfo(info);
}

}  // namespace
}  // namespace traverse
