// Interop: files written by Traverse are read by third-party readers.
// - PLY (binary and ascii): Debian's CloudCompare (apt package `cloudcompare`), headless with
//   QT_QPA_PLATFORM=offscreen, exporting ASC; point count and coordinates must match.
//   (Debian's CloudCompare 2.11 has no LAS or PCD plugin.)
// - LAS 1.2 and PCD binary/ascii: loaders.gl (npm, global: @loaders.gl/core,
//   @loaders.gl/las, @loaders.gl/pcd) run by node; point count and first point must match.
// A missing CloudCompare skips its test with the reason; missing loaders.gl fails its test
// (NpmReaders.hpp: installer/install-deps.sh installs it, as it does every npm reader).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "CloudTestUtil.hpp"
#include "NpmReaders.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

namespace fs = std::filesystem;

bool haveCloudCompare() { return test::runCommand("command -v CloudCompare") == 0; }

// Reads the .asc CloudCompare exported: "x y z [r g b] [scalar...]" per line.
std::vector<Eigen::Vector3d> readAsc(const std::string& path) {
  std::vector<Eigen::Vector3d> pts;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '/' || line[0] == '#') continue;
    std::istringstream ss(line);
    Eigen::Vector3d p;
    if (ss >> p.x() >> p.y() >> p.z()) pts.push_back(p);
  }
  return pts;
}

TEST(Interop, CloudCompareReadsOurPly) {
  if (!haveCloudCompare()) GTEST_SKIP() << "CloudCompare not installed (apt-get install cloudcompare)";
  const std::string dir = test::scratchDir();
  const PointCloud cloud = test::makeRoomCloud(5000, Eigen::Vector3d(1000.0, 2000.0, 50.0));
  for (bool binary : {true, false}) {
    const std::string name = binary ? "room_bin" : "room_ascii";
    CloudWriteOptions o;
    o.binary = binary;
    ASSERT_TRUE(writeCloudFile(dir + "/" + name + ".ply", cloud, o).ok());
    std::string log;
    const int rc = test::runCommand("cd '" + dir + "' && QT_QPA_PLATFORM=offscreen timeout 120 "
                                    "CloudCompare -SILENT -NO_TIMESTAMP -O " + name +
                                    ".ply -C_EXPORT_FMT ASC -SAVE_CLOUDS", &log);
    ASSERT_EQ(rc, 0) << log;
    EXPECT_NE(log.find("Found one cloud with 5000 points"), std::string::npos) << log;
    const auto pts = readAsc(dir + "/" + name + ".asc");
    ASSERT_EQ(pts.size(), cloud.size()) << log;
    // CloudCompare shifts large coordinates itself; these are small enough to stay put.
    for (std::size_t i = 0; i < pts.size(); ++i) {
      ASSERT_LT((pts[i] - cloud.world(i)).cwiseAbs().maxCoeff(), 1e-3) << name << " point " << i;
    }
  }
}

TEST(Interop, LoadersGlReadsOurLasAndPcd) {
  const std::string modules =
      test::npmRootWith({"@loaders.gl/core", "@loaders.gl/las", "@loaders.gl/pcd"});
  if (modules.empty()) GTEST_FAIL() << test::npmReaderMissing("loaders.gl");
  const std::string dir = test::scratchDir();
  // loaders.gl hands out float32 positions, so keep coordinates where a float has 0.1 mm.
  const PointCloud cloud = test::makeRoomCloud(4000, Eigen::Vector3d(812.0, -433.0, 12.0));
  struct Case { const char* file; int lasMinor; bool binary; };
  // loaders.gl 4.4 reads LAS <= 1.3 only ("Only file versions <= 1.3 are supported"), so our
  // LAS 1.4 output is checked by the independent numpy reader in CloudRoundTripTest instead.
  for (const Case c : {Case{"room12.las", 2, true}, Case{"room_bin.pcd", 4, true},
                       Case{"room_ascii.pcd", 4, false}}) {
    CloudWriteOptions o;
    o.lasVersionMinor = c.lasMinor;
    o.binary = c.binary;
    const std::string path = dir + "/" + c.file;
    ASSERT_TRUE(writeCloudFile(path, cloud, o).ok());
    std::string out;
    const int rc = test::runCommand("NODE_PATH='" + modules + "' node " + test::sourceDir() +
                                    "/tests/engine/io/cloud/loadersgl_count.mjs '" + path + "'", &out);
    ASSERT_EQ(rc, 0) << c.file << ": " << out;
    EXPECT_NE(out.find("count=" + std::to_string(cloud.size())), std::string::npos) << c.file << ": " << out;
    double x0 = 0, y0 = 0, z0 = 0;
    const auto at = out.find("x0=");
    ASSERT_NE(at, std::string::npos) << out;
    ASSERT_EQ(std::sscanf(out.c_str() + at, "x0=%lf y0=%lf z0=%lf", &x0, &y0, &z0), 3) << out;
    const Eigen::Vector3d w = cloud.world(0);
    EXPECT_NEAR(x0, w.x(), 2e-3) << c.file;
    EXPECT_NEAR(y0, w.y(), 2e-3) << c.file;
    EXPECT_NEAR(z0, w.z(), 2e-3) << c.file;
  }
}

}  // namespace
}  // namespace traverse
