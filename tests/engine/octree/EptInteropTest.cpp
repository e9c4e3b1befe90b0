// What Traverse's EPT writer produces, read by outside code: QGIS 3.22's EPT provider
// (Debian's python3-qgis; tests/interop/ept_qgis.py reads every point through it), copc.js's
// hierarchy parser with Potree's EPT tile decoder (npm copc@0.0.8, potree-core@1.0.7;
// tests/interop/ept_read.js), and an independent numpy reader written from the EPT
// specification (tests/interop/ept_spec_check.py). PDAL is not in Debian 12.
// Each must find the same point count and bounds as the input (to the 0.1 mm resolution).
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "BuildingCloud.hpp"
#include "NpmReaders.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/cloud/CloudWriter.hpp"
#include "octree/EptBuilder.hpp"

namespace traverse::octree {
namespace {

using Json = nlohmann::json;

Json runJson(const std::string& command) {
  std::string out;
  const int rc = test::runCommand(command, &out);
  EXPECT_EQ(rc, 0) << command << "\n" << out;
  const auto start = out.find('{');
  if (start == std::string::npos) return Json::object();
  return Json::parse(out.substr(start), nullptr, false);
}

void expectSameBounds(const Json& j, const Bounds& b, double margin, const std::string& who) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j["min"][a].get<double>(), b.min[a], margin) << who << " axis " << a;
    EXPECT_NEAR(j["max"][a].get<double>(), b.max[a], margin) << who << " axis " << a;
  }
}

void checkWithOutsideReaders(const std::string& cloudPath, const std::string& eptDir,
                             const IndexSettings& settings) {
  auto input = readCloudFile(cloudPath);
  ASSERT_TRUE(input.ok()) << input.error().message;
  auto r = buildEpt({cloudPath}, eptDir, settings);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Bounds b = input->bounds();
  // Resolution 0.1 mm, plus Potree's float32 positions relative to a node's corner.
  const double margin = 2e-4;

  const std::string npm = test::npmRootWith({"copc", "potree-core/package.json"});
  ASSERT_FALSE(npm.empty()) << test::npmReaderMissing("copc@0.0.8 or potree-core@1.0.7");
  const Json potree = runJson("NODE_PATH='" + npm + "' node " + test::sourceDir() +
                              "/tests/interop/ept_read.js '" + eptDir + "'");
  ASSERT_TRUE(potree.is_object() && potree.contains("points")) << potree.dump();
  EXPECT_EQ(potree["points"].get<std::uint64_t>(), input->size());
  EXPECT_EQ(potree["hierarchyPoints"].get<std::uint64_t>(), input->size());
  EXPECT_EQ(potree["decodedPoints"].get<std::uint64_t>(), input->size());
  EXPECT_EQ(potree["nodes"].get<std::size_t>(), r->nodes);
  EXPECT_EQ(potree["colour"].get<bool>(), input->has(kColor));
  expectSameBounds(potree, b, margin, "copc.js + Potree");

  // QGIS's Qt makes temporary files and a runtime folder: both go into the test's scratch
  // folder beside the EPT, not the machine's /tmp.
  const std::string qgisTemp = (std::filesystem::path(eptDir).parent_path() / "qgis-tmp").string();
  std::filesystem::create_directories(qgisTemp);
  const Json qgis = runJson("TMPDIR='" + qgisTemp + "' XDG_RUNTIME_DIR='" + qgisTemp +
                            "/runtime' /usr/bin/python3 " + test::sourceDir() +
                            "/tests/interop/ept_qgis.py '" + eptDir + "' 2>/dev/null");
  ASSERT_TRUE(qgis.is_object() && qgis.contains("valid"))
      << "QGIS did not answer (is python3-qgis installed? run installer/install-deps.sh)";
  ASSERT_TRUE(qgis["valid"].get<bool>()) << "QGIS does not take the EPT as a point-cloud layer";
  EXPECT_EQ(qgis["points"].get<std::uint64_t>(), input->size());
  EXPECT_EQ(qgis["read"].get<std::uint64_t>(), input->size());
  expectSameBounds(qgis, b, margin, "QGIS");

  const Json spec = runJson("/usr/bin/python3 " + test::sourceDir() +
                            "/tests/interop/ept_spec_check.py '" + eptDir + "'");
  ASSERT_TRUE(spec.is_object() && spec.contains("points")) << spec.dump();
  EXPECT_EQ(spec["points"].get<std::uint64_t>(), input->size());
  EXPECT_EQ(spec["hierarchyPoints"].get<std::uint64_t>(), input->size());
  EXPECT_EQ(spec["nodes"].get<std::size_t>(), r->nodes);
  expectSameBounds(spec, b, margin, "the spec reader");
}

TEST(EptInterop, GeneratedBuildingReadByQgisPotreeAndTheSpec) {
  const std::string dir = test::scratchDir();
  const std::string ply = dir + "/building.ply";
  CloudWriter w;
  ASSERT_TRUE(w.open(ply, kIntensity | kColor | kTime | kLabel).ok());
  test::generateBuilding(120000, 50000, 3, [&](const PointCloud& c) { ASSERT_TRUE(w.write(c).ok()); });
  ASSERT_TRUE(w.close().ok());
  IndexSettings s;
  s.span = 64;
  s.maxBucketPoints = 8000;
  checkWithOutsideReaders(ply, dir + "/ept", s);
}

TEST(EptInterop, PagedHierarchyReadByQgisPotreeAndTheSpec) {
  const std::string dir = test::scratchDir();
  const std::string ply = dir + "/building.ply";
  CloudWriter w;
  ASSERT_TRUE(w.open(ply, kIntensity).ok());
  test::generateBuilding(60000, 30000, 4, [&](const PointCloud& c) { ASSERT_TRUE(w.write(c).ok()); });
  ASSERT_TRUE(w.close().ok());
  IndexSettings s;
  s.span = 16;
  s.topLevels = 2;
  s.hierarchyPageNodes = 500;  // the hierarchy is paged at depth 2
  checkWithOutsideReaders(ply, dir + "/ept", s);
}

TEST(EptInterop, RealLasFileReadByQgisPotreeAndTheSpec) {
  const std::string dir = test::scratchDir();
  checkWithOutsideReaders(test::realData("pointcloud/las/vegetation_1_3.las"), dir + "/ept", {});
}

}  // namespace
}  // namespace traverse::octree
