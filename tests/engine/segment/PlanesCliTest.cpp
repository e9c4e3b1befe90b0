// `traverse planes`, run in-process as a user calls it: planes.json's keys, the labelled
// cloud, and the exit codes of wrong flags and bad files.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "CliRun.hpp"
#include "SceneReference.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::traverseCli;

// The lab-13m reference cloud as a PLY file, once per process.
const std::string& labPly() {
  static const std::string path = [] {
    const std::string file = test::processScratchDir("planes_cli") + "/lab.ply";
    EXPECT_TRUE(writeCloudFile(file, test::sceneReference("lab-13m", 3).cloud).ok());
    return file;
  }();
  return path;
}

TEST(PlanesCli, WritesPlanesJsonAndACloudWithPlaneIds) {
  const std::string dir = test::scratchDir();
  const auto r = traverseCli({"planes", labPly(), "--out", dir + "/planes.json", "--threshold",
                              "0.1", "--min-area", "0.5", "--cloud", dir + "/planes.ply"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("planes: "), std::string::npos) << r.out;
  std::ifstream in(dir + "/planes.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["planes"].is_array());
  ASSERT_GE(j["planes"].size(), 10u);
  std::set<std::string> classes;
  for (const auto& p : j["planes"]) {
    for (const char* key : {"id", "class", "normal", "d", "inliers", "rms", "area", "hull"}) {
      ASSERT_TRUE(p.contains(key)) << key;
    }
    const Eigen::Vector3d n(p["normal"][0], p["normal"][1], p["normal"][2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    ASSERT_GE(p["hull"].size(), 3u);
    // The outline lies on the plane.
    for (const auto& q : p["hull"]) {
      const Eigen::Vector3d x(q[0], q[1], q[2]);
      EXPECT_NEAR(n.dot(x), p["d"].get<double>(), 0.1);
    }
    classes.insert(p["class"].get<std::string>());
  }
  EXPECT_EQ(classes, (std::set<std::string>{"floor", "ceiling", "wall", "pillar", "other"}));
  auto cloud = readCloudFile(dir + "/planes.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_TRUE(cloud->has(kPlaneId));
  std::vector<std::size_t> count(j["planes"].size(), 0);
  for (const std::int32_t id : cloud->planeId) {
    ASSERT_GE(id, -1);
    ASSERT_LT(id, static_cast<std::int32_t>(count.size()));
    if (id >= 0) ++count[id];
  }
  for (const auto& p : j["planes"]) {
    EXPECT_EQ(count[p["id"].get<std::size_t>()], p["inliers"].get<std::size_t>());
  }
}

TEST(PlanesCli, WrongFlagsExitTwoAndBadFilesOne) {
  const std::string dir = test::scratchDir();
  const std::string out = dir + "/p.json";
  EXPECT_EQ(traverseCli({"planes", labPly()}).code, 2);      // no --out
  EXPECT_EQ(traverseCli({"planes", "--out", out}).code, 2);  // no IN
  EXPECT_EQ(traverseCli({"planes", labPly(), "--out", out, "--threshold", "x"}).code, 2);
  EXPECT_EQ(traverseCli({"planes", labPly(), "--out", out, "--threshold", "0"}).code, 2);
  EXPECT_EQ(traverseCli({"planes", labPly(), "--out", out, "--min-area", "-1"}).code, 2);
  EXPECT_EQ(traverseCli({"planes", labPly(), "--out", out, "--bogus"}).code, 2);
  const auto missing = traverseCli({"planes", dir + "/none.ply", "--out", out});
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  PointCloud empty;
  ASSERT_TRUE(writeCloudFile(dir + "/empty.ply", empty).ok());
  const auto none = traverseCli({"planes", dir + "/empty.ply", "--out", out});
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("no points"), std::string::npos) << none.err;
  const auto help = traverseCli({"planes", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(help.out.rfind("Usage: traverse planes", 0), 0u) << help.out;
}

}  // namespace
}  // namespace traverse
