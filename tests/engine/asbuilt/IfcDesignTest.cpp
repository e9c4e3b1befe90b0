// An IFC as the design model (issue 14 items 6 and 7 on IFC): the real IfcOpenHouse is built
// with its north wall 5 cm off (the wall's placement moved in a copy of the file), surveyed
// by `traverse simulate --model` inside the house, and the survey compared with the original
// file by `traverse asbuilt`: the north wall shows at 5 cm, every other element at 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "CliRun.hpp"
#include "TestData.hpp"
#include "asbuilt/DesignIndex.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse {
namespace {

// IfcOpenHouse's north wall stands at y = 5000 mm (its placement's point #218).
constexpr const char* kNorthWallPoint = "#218=IFCCARTESIANPOINT((0.,5000.,0.));";
constexpr const char* kMovedPoint = "#218=IFCCARTESIANPOINT((0.,5050.,0.));";

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Row {
  std::string name;
  long points = 0;
  double median = 0;
  bool off = false;
};

// deviations.csv: element, "name", points, offset_points, nx, ny, nz, mean, median, rms,
// mean distance, off, sentence.
std::vector<Row> readDeviations(const std::string& path) {
  std::ifstream csv(path);
  std::string line;
  std::getline(csv, line);
  std::vector<Row> rows;
  while (std::getline(csv, line)) {
    const auto q0 = line.find('"'), q1 = line.find('"', q0 + 1);
    Row r;
    r.name = line.substr(q0 + 1, q1 - q0 - 1);
    std::vector<std::string> f;
    std::stringstream rest(line.substr(q1 + 2));
    for (std::string s; std::getline(rest, s, ',');) f.push_back(s);
    r.points = std::stol(f.at(0));
    r.median = f.at(6).empty() ? 0.0 : std::stod(f.at(6));
    r.off = f.at(9) == "yes";
    rows.push_back(r);
  }
  return rows;
}

TEST(IfcDesign, IfcOpenHouseBuiltWithItsNorthWallOffShowsItAndNothingElse) {
  const std::string dir = test::scratchDir();
  const std::string design = test::realData("ifc/IfcOpenHouse_ifcopenshell_ifc4.ifc");
  std::string text = readText(design);
  const auto at = text.find(kNorthWallPoint);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string(kNorthWallPoint).size(), kMovedPoint);
  ASSERT_TRUE(writeFileAtomically(dir + "/built.ifc", text).ok());
  // A walk through the middle of the house (inside 9.3 x 4.6 m: x -4.64..4.64, y 0.18..4.82).
  ASSERT_TRUE(
      writeFileAtomically(dir + "/walk.json", R"({"path": [[-3.5, 2.5], [3.5, 2.5]]})").ok());

  auto run =
      test::traverseCli({"simulate", "--model", dir + "/built.ifc", "--path", dir + "/walk.json",
                         "--out", dir + "/survey", "--duration", "8", "--no-cameras"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(run.err.find("warning") == std::string::npos) << run.err;
  EXPECT_NE(run.out.find("model built: 14 elements"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("floor at 0 m"), std::string::npos) << run.out;  // the footing's top

  // The reference cloud samples the built model's faces (measured: the farthest point
  // 2.3e-7 m from it, float coordinates; bound 1 mm).
  auto built = mesh::readModel(dir + "/built.ifc");
  ASSERT_TRUE(built.ok()) << built.error().message;
  auto index = asbuilt::DesignIndex::create(*built);
  ASSERT_TRUE(index.ok());
  auto cloud = readCloudFile(dir + "/survey/gt_cloud.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_GT(cloud->size(), 300000u);  // measured 1098484, bound 300000
  double farthest = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    farthest = std::max(farthest, std::abs((*index)->nearest(cloud->world(i)).distance));
  }
  std::cout << "IfcOpenHouse as built: " << cloud->size() << " reference points, the farthest "
            << farthest << " m from the model\n";
  EXPECT_LT(farthest, 1e-3);

  // Against the original file: the north wall 5 cm off towards +y, every other element
  // on its design (measured: 5.00 cm; the others 0.0000 m; bounds 5 +- 0.5 cm and 1 mm).
  run = test::traverseCli(
      {"asbuilt", dir + "/survey/gt_cloud.ply", design, "--out", dir + "/dev.csv"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("North wall is 5.0 cm off its design face (towards +y)"),
            std::string::npos)
      << run.out;
  const auto rows = readDeviations(dir + "/dev.csv");
  ASSERT_EQ(rows.size(), 14u);
  std::size_t measured = 0;
  for (const auto& r : rows) {
    SCOPED_TRACE(r.name);
    if (r.points == 0) continue;  // the stair outside the door is not seen from inside
    ++measured;
    if (r.name == "North wall") {
      EXPECT_NEAR(r.median, 0.05, 0.005);
      EXPECT_TRUE(r.off);
    } else {
      EXPECT_LE(std::abs(r.median), 0.001);
      EXPECT_FALSE(r.off);
    }
  }
  EXPECT_GE(measured, 13u);  // measured 13 (all but the stair flight)

  // Against the model it was surveyed from: nothing off.
  run = test::traverseCli(
      {"asbuilt", dir + "/survey/gt_cloud.ply", dir + "/built.ifc", "--out", dir + "/same.csv"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("0 elements off their design"), std::string::npos) << run.out;

  // Bad designs: one sentence each.
  ASSERT_TRUE(writeFileAtomically(dir + "/notes.ifc", "not an IFC\n").ok());
  ASSERT_TRUE(writeFileAtomically(dir + "/cut.ifc", text.substr(0, text.size() / 3)).ok());
  for (const auto& bad : {dir + "/notes.ifc", dir + "/cut.ifc"}) {
    SCOPED_TRACE(bad);
    run = test::traverseCli(
        {"asbuilt", dir + "/survey/gt_cloud.ply", bad, "--out", dir + "/bad.csv"});
    EXPECT_EQ(run.code, 1);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    run = test::traverseCli({"simulate", "--model", bad, "--out", dir + "/bad"});
    EXPECT_EQ(run.code, 1);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
}

}  // namespace
}  // namespace traverse
