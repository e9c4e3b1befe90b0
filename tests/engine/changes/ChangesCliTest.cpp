// `traverse changes`, run in-process as a user calls it: on the two SLAM results of
// seminar-epochs (changes.json's keys and classes, changes.ply's colours), and the exit codes
// of wrong flags and bad inputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "CliRun.hpp"
#include "EpochSessions.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::traverseCli;

TEST(ChangesCli, WritesChangesJsonAndAColouredCloud) {
  const auto e1 = test::seminarEpoch(1);
  const auto e2 = test::seminarEpoch(2);
  ASSERT_FALSE(::testing::Test::HasFailure());
  const std::string dir = test::scratchDir() + "/out";
  const auto r = traverseCli({"changes", e1.slam, e2.slam, "--out", dir, "--voxel", "0.05",
                              "--min-volume", "0.03"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("changes: "), std::string::npos) << r.out;
  std::ifstream in(dir + "/changes.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.at("changes").is_array());
  std::map<std::string, int> classes;
  for (const auto& c : j["changes"]) {
    classes[c.at("class").get<std::string>()]++;
    EXPECT_EQ(c.at("box").at("min").size(), 3u);
    EXPECT_EQ(c.at("box").at("max").size(), 3u);
    EXPECT_GT(c.at("points").get<std::size_t>(), 0u);
    EXPECT_GE(c.at("volume").get<double>(), 0.03);
  }
  // seminar-epochs: the cabinet and four chairs added, the door removed, the new room unobserved.
  EXPECT_GE(classes["added"], 5);
  EXPECT_GE(classes["removed"], 1);
  EXPECT_GE(classes["unobserved"], 1);
  EXPECT_EQ(j.at("registration").at("T_a_b").size(), 4u);
  EXPECT_LT(j.at("registration").at("rmse").get<double>(), 0.03);
  auto cloud = readCloudFile(dir + "/changes.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_TRUE(cloud->has(kColor));
  std::size_t red = 0, green = 0, grey = 0;
  for (const auto& c : cloud->color) {
    red += c == Rgb{220, 30, 30};
    green += c == Rgb{30, 200, 40};
    grey += c == Rgb{150, 150, 150};
  }
  EXPECT_GT(red, 100u);
  EXPECT_GT(green, 1000u);
  EXPECT_GT(grey, cloud->size() / 2);
}

TEST(ChangesCli, BadInputGivesOneLineAndExitCode) {
  const std::string dir = test::scratchDir();
  auto r = traverseCli({"changes", dir});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("traverse changes: give two epochs"), std::string::npos) << r.err;
  r = traverseCli({"changes", dir, dir});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give --out DIR"), std::string::npos) << r.err;
  r = traverseCli({"changes", dir, dir, "--out", dir + "/o", "--voxel", "-1"});
  EXPECT_EQ(r.code, 2) << r.err;
  r = traverseCli({"changes", dir, dir, "--out", dir + "/o", "--voxel", "0"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the voxel must be"), std::string::npos) << r.err;
  r = traverseCli({"changes", dir, dir, "--out", dir + "/o", "--min-volume", "abc"});
  EXPECT_EQ(r.code, 2) << r.err;
  // A folder without a SLAM result.
  r = traverseCli({"changes", dir, dir, "--out", dir + "/o"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is no SLAM result"), std::string::npos) << r.err;
  // An empty cloud with a pose tree.
  std::filesystem::create_directories(dir + "/empty");
  PointCloud empty;
  empty.setFields(kPoseId);
  ASSERT_TRUE(writeCloudFile(dir + "/empty/cloud.ply", empty).ok());
  std::ofstream(dir + "/empty/posetree.json") << R"({"keyframes": [{"id": 0, "position": [0, 0, 0]}]})";
  r = traverseCli({"changes", dir + "/empty", dir + "/empty", "--out", dir + "/o"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("holds no points"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = traverseCli({"changes", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Usage: traverse changes A B --out DIR"), std::string::npos);
}

}  // namespace
}  // namespace traverse
