// Design versus as-built (issue 14 item 6): lab-13m is built with its north wall ("Wall 2")
// 5 cm off its design; a simulated survey of the building as built, compared with the
// design, shows that wall at 5 +- 1 cm and every other element within 1 cm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "CliRun.hpp"
#include "Surveys.hpp"
#include "TestData.hpp"
#include "asbuilt/Deviations.hpp"
#include "compare/CompareJson.hpp"
#include "io/cloud/CloudFile.hpp"
#include "mesh/MeshFile.hpp"
#include "sim/ModelScene.hpp"

namespace traverse {
namespace {

constexpr int kMovedWall = 1;    // "Wall 2", the north wall (normal +y)
constexpr double kShift = 0.05;  // [m]

struct Built {
  std::vector<mesh::TriangleMesh> design;
  PointCloud survey;
};

// The design, and a survey of the building as built (the moved wall), in the design's frame:
// simulated once per test process (a copy for each test, which may move its survey).
Built builtLab() {
  static const Built once = [] {
    Built b;
    const std::string dir = test::scratchDir("built-lab");
    b.design = test::labModel("");  // lab-13m as drawn
    test::labModel(dir + "/built.obj", kMovedWall, kShift);
    sim::ModelSceneSettings ms;
    ms.path = "lab-13m";
    auto built = sim::loadModelScene(dir + "/built.obj", ms);
    EXPECT_TRUE(built.ok());
    if (!built) return b;
    auto session = sim::Session::create(built->scene, test::quickSettings(12.0));
    EXPECT_TRUE(session.ok());
    if (session) b.survey = test::worldSweeps(**session, 4);
    return b;
  }();
  return once;
}

void expectOnlyTheMovedWallOff(const asbuilt::DeviationResult& r) {
  ASSERT_EQ(r.elements.size(), 10u);
  for (std::size_t k = 0; k < r.elements.size(); ++k) {
    const auto& e = r.elements[k];
    SCOPED_TRACE(e.name);
    ASSERT_GT(e.offsetPoints, 1000u);  // measured 5169 at least (Column 1), bound 1000
    if (static_cast<int>(k) == kMovedWall) {
      EXPECT_EQ(e.name, "Wall 2");
      EXPECT_NEAR(e.normal.y(), 1.0, 1e-9);
      EXPECT_NEAR(e.medianOffset, kShift, 0.01);
      EXPECT_TRUE(e.off);
      EXPECT_EQ(e.sentence.rfind("Wall 2 is ", 0), 0u) << e.sentence;
      EXPECT_NE(e.sentence.find("towards +y"), std::string::npos) << e.sentence;
    } else {
      EXPECT_LE(std::abs(e.medianOffset), 0.01);
      EXPECT_FALSE(e.off);
    }
  }
}

TEST(Asbuilt, AWallBuiltFiveCentimetresOffShowsAtFiveAndNoOtherElement) {
  auto b = builtLab();
  ASSERT_GT(b.survey.size(), 300000u);  // measured 811902, bound 300000
  auto r = asbuilt::compareToDesign(b.survey, b.design);
  ASSERT_TRUE(r.ok()) << r.error().message;
  // Measured: Wall 2 at +4.94 cm, every other element within 0.03 cm (the median of the
  // VLP-16's 1.5 cm noise); bounds 5 +- 1 cm and 1 cm.
  expectOnlyTheMovedWallOff(*r);
  EXPECT_EQ(r->distance.size(), b.survey.size());
  EXPECT_LT(double(r->beyond) / double(b.survey.size()), 0.01);
}

TEST(Asbuilt, RegistrationRecoversAShiftedTurnedSurveyBeforeMeasuring) {
  auto b = builtLab();
  // The survey as a scanner in its own frame would give it: 10 cm and 2 degrees off.
  const Eigen::Isometry3d T_design_survey =
      Eigen::Translation3d(0.08, -0.06, 0.0) *
      Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  compare::moveCloud(b.survey, T_design_survey.inverse());
  asbuilt::DeviationSettings s;
  s.registerSurvey = true;
  auto r = asbuilt::compareToDesign(b.survey, b.design, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->registration);
  // Measured: the transform recovered to 1.4 mm and 0.017 deg (the moved wall's points are
  // a minority the robust kernel lets go), then Wall 2 at +4.62 cm and every other element
  // within 0.36 cm; bounds 5 mm, 0.05 deg, 5 +- 1 cm and 1 cm. The plane-based coarse
  // alignment found no shared planes on this VLP-16 survey when measured (six planes, a
  // sparse floor: see docs/asbuilt.md), so ICP ran from the survey as it lies, with a
  // warning; either path must recover the pose, and a fallback must say so.
  std::cout << "registration path: "
            << (r->registration->coarse ? "coarse alignment, then ICP"
                                        : "ICP from the survey as it lies")
            << '\n';
  if (r->registration->coarse) {
    EXPECT_TRUE(r->warnings.empty());
  } else {
    ASSERT_EQ(r->warnings.size(), 1u);
    EXPECT_NE(r->warnings[0].find("ICP from the survey as it lies"), std::string::npos);
  }
  const Eigen::Isometry3d error = r->registration->T_a_b * T_design_survey.inverse();
  std::cout << "recovered within " << error.translation().norm() * 1000 << " mm, "
            << Eigen::AngleAxisd(error.rotation()).angle() * 180 / M_PI << " deg\n";
  EXPECT_LT(error.translation().norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(error.rotation()).angle() * 180 / M_PI, 0.05);
  expectOnlyTheMovedWallOff(*r);
}

TEST(Asbuilt, BadDesignsAndSurveysGiveOneSentence) {
  PointCloud empty;
  const std::vector<mesh::TriangleMesh> none;
  auto r = asbuilt::compareToDesign(empty, none);
  EXPECT_FALSE(r.ok());
  PointCloud one;
  one.positions.emplace_back(0.f, 0.f, 0.f);
  r = asbuilt::compareToDesign(one, {mesh::TriangleMesh{}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no triangle"), std::string::npos) << r.error().message;
}

// The commands as a user runs them: simulate --model the building as built, then asbuilt.
TEST(AsbuiltCli, SimulatedAsBuiltAgainstTheDesign) {
  const std::string dir = test::scratchDir();
  test::labModel(dir + "/design.obj");
  test::labModel(dir + "/built.obj", kMovedWall, kShift);
  auto run = test::traverseCli({"simulate", "--model", dir + "/built.obj", "--path", "lab-13m",
                                "--out", dir + "/survey", "--duration", "8", "--no-cameras"});
  ASSERT_EQ(run.code, 0) << run.err;
  run = test::traverseCli({"asbuilt", dir + "/survey/gt_cloud.ply", dir + "/design.obj", "--out",
                           dir + "/dev.csv", "--json", dir + "/dev.json", "--cloud",
                           dir + "/dev.ply"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("Wall 2 is 5.0 cm off its design face (towards +y)"), std::string::npos)
      << run.out;
  std::ifstream csv(dir + "/dev.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("element,name,points,", 0), 0u);
  int rows = 0, off = 0;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.find(",yes,") != std::string::npos) {
      ++off;
      EXPECT_EQ(line.rfind("1,\"Wall 2\",", 0), 0u) << line;
    }
  }
  EXPECT_EQ(rows, 10);
  EXPECT_EQ(off, 1);
  auto cloud = readCloudFile(dir + "/dev.ply");
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(cloud->scalarName, "distance");
  EXPECT_TRUE(cloud->has(kPlaneId) && cloud->has(kColor));
  std::ifstream json(dir + "/dev.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"off\": ["), std::string::npos);

  // Bad input: a non-mesh design, a cloud without faces, an empty mesh; a design in mm warns.
  std::ofstream(dir + "/plan.json") << "{}";
  std::ofstream(dir + "/empty.obj") << "# nothing\n";
  for (const auto& bad : {dir + "/plan.json", dir + "/empty.obj", dir + "/survey/gt_cloud.ply",
                          dir + "/design.ifc"}) {
    SCOPED_TRACE(bad);
    run =
        test::traverseCli({"asbuilt", dir + "/survey/gt_cloud.ply", bad, "--out", dir + "/x.csv"});
    EXPECT_NE(run.code, 0);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  run =
      test::traverseCli({"asbuilt", dir + "/survey", dir + "/design.obj", "--out", dir + "/x.csv"});
  EXPECT_EQ(run.code, 1);  // a folder that is no SLAM result: no cloud.ply
  EXPECT_NE(run.err.find("is a folder without cloud.ply (not a SLAM result)"), std::string::npos)
      << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_EQ(test::traverseCli({"asbuilt", dir + "/design.obj", "--out", dir + "/x.csv"}).code, 2);
  EXPECT_EQ(test::traverseCli({"asbuilt", "a.ply", "b.obj"}).code, 2);
}

TEST(AsbuiltCli, ADesignInMillimetresIsWarned) {
  const std::string dir = test::scratchDir();
  auto meshes = test::labModel(dir + "/design.obj");
  for (auto& m : meshes) {
    for (auto& v : m.vertices) v *= 1000.0;
  }
  ASSERT_TRUE(mesh::writeMeshes(dir + "/design-mm.obj", meshes).ok());
  PointCloud floor;  // a few points on the floor, in metres
  for (int i = 0; i < 100; ++i) floor.positions.emplace_back(1.0f + 0.1f * i, 2.0f, 0.0f);
  ASSERT_TRUE(writeCloudFile(dir + "/floor.ply", floor).ok());
  auto run = test::traverseCli(
      {"asbuilt", dir + "/floor.ply", dir + "/design-mm.obj", "--out", dir + "/mm.csv"});
  EXPECT_NE(run.err.find("millimetres, give --model-scale 0.001"), std::string::npos) << run.err;
  run = test::traverseCli({"asbuilt", dir + "/floor.ply", dir + "/design-mm.obj", "--out",
                           dir + "/m.csv", "--model-scale", "0.001"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.err.find("millimetres"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("100 of 100 points"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace traverse
