// The IFC4 model of a plan: our own check passes on it and catches broken files, and npm's
// web-ifc (the geometry referee) meshes every wall with its openings cut: its volume is the
// wall's box less the openings' boxes, its bounding box the plan's within 1 mm. The plans
// are the simulated seed buildings as drawn (the scene JSON's walls, doors and windows, and
// rooms from their named dimensions), so every expected figure is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "bim/IfcCheck.hpp"
#include "bim/IfcWriter.hpp"
#include "bim/PlanDxf.hpp"
#include "bim/PlanJson.hpp"
#include "core/AtomicFile.hpp"
#include "CliRun.hpp"
#include "ModelChecks.hpp"
#include "NpmReaders.hpp"
#include "ScenePlans.hpp"
#include "sim/Scene.hpp"
#include "TestData.hpp"

namespace traverse::bim {
namespace {

using test::rectangleRoom;
using test::scenePlan;
using test::seedPlan;

TEST(Ifc, Lab13mModelPassesTheCheckAndWebIfcCutsItsOpenings) {
  test::checkModel(seedPlan("lab-13m"), "lab-13m");
}

TEST(Ifc, Flat4RoomsModelPassesTheCheckAndWebIfcCutsItsOpenings) {
  test::checkModel(seedPlan("flat-4-rooms"), "flat-4-rooms");
}

TEST(Ifc, Corridor55mModelPassesTheCheckAndWebIfcCutsItsOpenings) {
  test::checkModel(seedPlan("corridor-55m"), "corridor-55m");
}

// The same three models in IFC2X3 (older Revit): our check against the 2X3 schema, web-ifc's
// meshes with the same volumes and boxes as the IFC4 models'.
TEST(Ifc, Ifc2x3ModelsPassTheCheckAndWebIfcCutsTheirOpenings) {
  for (const char* scene : {"lab-13m", "flat-4-rooms", "corridor-55m"}) {
    SCOPED_TRACE(scene);
    test::checkModel(seedPlan(scene), std::string(scene) + "-2x3", IfcSchema::Ifc2x3);
  }
}

// What differs between the schemas is what the 2X3 check demands: an IFC4 wall in a 2X3
// file has an attribute too many, an entity without its owner history is refused.
TEST(Ifc, Ifc2x3CheckHoldsTheFileToThatSchema) {
  const auto plan = scenePlan("lab-13m", {rectangleRoom("Lab", 0, 0, 13.0, 5.5, 2.3)});
  IfcSettings s;
  s.schema = IfcSchema::Ifc2x3;
  s.timestamp = "2026-12-21T10:00:00";
  auto text = planToIfc(plan, s);
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("FILE_SCHEMA(('IFC2X3'))"), std::string::npos);
  EXPECT_NE(text->find(",.ADDED.,$,$,$,1797847200);"), std::string::npos);  // its time stamp
  auto report = checkIfc(*text);
  ASSERT_TRUE(report.ok());
  EXPECT_TRUE(report->errors.empty()) << report->errors.front();
  auto errorsOf = [&](const std::string& t) {
    auto r = checkIfc(t);
    EXPECT_TRUE(r.ok());
    return r ? r->errors : std::vector<std::string>{};
  };
  // The IFC4 file read as IFC2X3: its walls have 9 attributes, its roots no owner history.
  auto ifc4 = planToIfc(plan);
  ASSERT_TRUE(ifc4.ok());
  std::string as2x3 = *ifc4;
  as2x3.replace(as2x3.find("'IFC4'"), 6, "'IFC2X3'");
  const auto errors = errorsOf(as2x3);
  ASSERT_FALSE(errors.empty());
  bool attributes = false, owner = false;
  for (const auto& e : errors) {
    attributes |= e.find("IFCWALL has 9 attributes, IFC2X3 has 8") != std::string::npos;
    owner |= e.find("attribute 2 is required but $") != std::string::npos;
  }
  EXPECT_TRUE(attributes);
  EXPECT_TRUE(owner);
  // The 2X3 file read as IFC4: its doors lack IFC4's three type attributes.
  std::string as4 = *text;
  as4.replace(as4.find("'IFC2X3'"), 8, "'IFC4'");
  bool door = false;
  for (const auto& e : errorsOf(as4)) door |= e.find("IFCDOOR has 10 attributes, IFC4 has 13") != std::string::npos;
  EXPECT_TRUE(door);
  EXPECT_EQ(ifcSchemaFromName("ifc2x3").value(), IfcSchema::Ifc2x3);
  EXPECT_FALSE(ifcSchemaFromName("IFC2X2").ok());
}

// A file none of us wrote (IfcOpenShell's IfcOpenHouse, IFC4, millimetres): no error, the
// millimetre unit and the five windows that fill no opening warned (both valid IFC), and the
// counts PROVENANCE.md lists.
TEST(Ifc, CheckPassesIfcOpenShellsHouseWithItsWarnings) {
  auto report = checkIfcFile(test::realData("ifc/IfcOpenHouse_ifcopenshell_ifc4.ifc"));
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_TRUE(report->errors.empty()) << report->errors.front();
  std::size_t mm = 0, freeWindows = 0;
  for (const auto& w : report->warnings) {
    mm += w == "lengths are in MILLI METRE, not metres";
    freeWindows += w.find("IFCWINDOW fills no opening") != std::string::npos;
  }
  EXPECT_EQ(mm, 1u);
  EXPECT_EQ(freeWindows, 5u);
  EXPECT_EQ(report->counts["IFCWALLSTANDARDCASE"], 4u);
  EXPECT_EQ(report->counts["IFCSLAB"], 2u);
  EXPECT_EQ(report->counts["IFCDOOR"], 1u);
  EXPECT_EQ(report->counts["IFCWINDOW"], 5u);
  EXPECT_EQ(report->counts["IFCOPENINGELEMENT"], 4u);
  EXPECT_EQ(report->counts["IFCROOF"], 1u);
}

TEST(Ifc, PlanJsonRoundTripsIntoTheSameModel) {
  const auto plan = scenePlan("flat-4-rooms", {rectangleRoom("Room C", 0, 0, 4.5, 3.5, 2.6)});
  auto back = planFromJson(planToJson(plan), "plan.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  auto a = planToIfc(plan), b = planToIfc(*back);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
}

// The check finds what is wrong in a broken copy of a good file.
TEST(Ifc, CheckFindsBrokenFiles) {
  const auto plan = scenePlan("lab-13m", {rectangleRoom("Lab", 0, 0, 13.0, 5.5, 2.3)});
  auto good = planToIfc(plan);
  ASSERT_TRUE(good.ok());
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string t = *good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    auto r = checkIfc(t);
    EXPECT_TRUE(r.ok());
    return r ? r->errors : std::vector<std::string>{};
  };
  auto report = checkIfc(*good);
  ASSERT_TRUE(report.ok());
  EXPECT_TRUE(report->errors.empty()) << report->errors.front();
  EXPECT_FALSE(broken(".METRE.", ".MILLIMETRE.").empty());        // no SI unit name
  EXPECT_FALSE(broken(".LENGTHUNIT.", ".TIMEUNIT.").empty());     // no length unit
  EXPECT_FALSE(broken(",.NOTDEFINED.);", ");").empty());          // an attribute short
  EXPECT_FALSE(broken("IFCRELVOIDSELEMENT", "IFCRELNESTS").empty());  // an unvoided opening
  EXPECT_FALSE(broken("IFCWALL('", "IFCWALL('!").empty());        // a bad GlobalId
  EXPECT_FALSE(checkIfc("not a STEP file").ok());
}

}  // namespace
}  // namespace traverse::bim

namespace traverse::bim {
namespace {

// The commands as a user calls them: export a plan, check it, and one-sentence errors
// (exit 1) for bad input, exit 2 for usage.
TEST(IfcCli, ExportAndCheckIfcAndTheirErrors) {
  const std::string dir = test::scratchDir();
  const auto plan = scenePlan("lab-13m", {rectangleRoom("Lab", 0, 0, 13.0, 5.5, 2.3)});
  ASSERT_TRUE(writeFileAtomically(dir + "/plan.json", planToJson(plan)).ok());
  auto r = test::traverseCli({"export", dir + "/plan.json", "--ifc", dir + "/lab.ifc"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 walls, 4 openings (1 doors, 3 windows), 1 spaces"), std::string::npos)
      << r.out;
  r = test::traverseCli({"check-ifc", dir + "/lab.ifc"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("0 errors, 0 warnings"), std::string::npos) << r.out;
  r = test::traverseCli(
      {"export", dir + "/plan.json", "--ifc", dir + "/lab2x3.ifc", "--ifc-schema", "IFC2X3"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("IFC2X3: 4 walls, 4 openings (1 doors, 3 windows), 1 spaces"),
            std::string::npos)
      << r.out;
  r = test::traverseCli({"check-ifc", dir + "/lab2x3.ifc"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("0 errors, 0 warnings"), std::string::npos) << r.out;
  r = test::traverseCli(
      {"export", dir + "/plan.json", "--ifc", dir + "/x.ifc", "--ifc-schema", "IFC2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is none of IFC4, IFC2X3"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.ifc"));

  ASSERT_TRUE(writeFileAtomically(dir + "/not.ifc", "ISO-10303-21;\nHEADER;\nENDSEC;\n").ok());
  r = test::traverseCli({"check-ifc", dir + "/not.ifc"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("traverse check-ifc: "), std::string::npos) << r.err;
  ASSERT_TRUE(writeFileAtomically(dir + "/bad.json", "{\"walls\": 3}").ok());
  r = test::traverseCli({"export", dir + "/bad.json", "--ifc", dir + "/x.ifc"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not a floor plan"), std::string::npos) << r.err;
  EXPECT_EQ(test::traverseCli({"export", dir + "/plan.json"}).code, 2);
  EXPECT_EQ(test::traverseCli({"floorplan"}).code, 2);
  r = test::traverseCli({"floorplan", dir + "/missing.ply", "--out", dir + "/p.json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("traverse floorplan: "), std::string::npos) << r.err;
}

}  // namespace
}  // namespace traverse::bim

namespace traverse::bim {
namespace {

// The 2-D plan as DXF, read by npm's dxf-parser: the five layers, and per layer the lines and
// texts the plan makes (4 per wall, 3 per opening, one per room edge, a dimension line and
// text per wall, one text per room).
TEST(PlanDxf, DxfParserReadsTheLayersAndCountsOfThePlan) {
  const std::string modules = test::npmRootWith({"dxf-parser"});
  if (modules.empty()) GTEST_FAIL() << test::npmReaderMissing("npm's dxf-parser");
  const auto plan = scenePlan("flat-4-rooms", {rectangleRoom("Room A", 0, 4.9, 4.7, 8.3, 2.6),
                                               rectangleRoom("Hall", 0, 3.6, 11.3, 4.8, 2.6)});
  DxfSummary n;
  const std::string dir = test::scratchDir();
  ASSERT_TRUE(writeFileAtomically(dir + "/plan.dxf", planToDxf(plan, &n)).ok());
  std::size_t openings = 0;
  for (const auto& w : plan.walls) openings += w.openings.size();
  EXPECT_EQ(n.walls, 4 * plan.walls.size());
  EXPECT_EQ(n.openings, 3 * openings);
  EXPECT_EQ(n.rooms, 8u);
  const std::string script = dir + "/dxf.js";
  ASSERT_TRUE(writeFileAtomically(script,
      "const DxfParser = require('dxf-parser');\n"
      "const fs = require('fs');\n"
      "const dxf = new DxfParser().parseSync(fs.readFileSync(process.argv[2], 'utf8'));\n"
      "const n = (t, l) => dxf.entities.filter(e => e.type === t && e.layer === l).length;\n"
      "const texts = dxf.entities.filter(e => e.type === 'TEXT' && e.layer === 'TEXT');\n"
      "console.log(Object.keys(dxf.tables.layer.layers).filter(l => l !== '0').sort().join(','),\n"
      "  n('LINE', 'WALLS'), n('LINE', 'OPENINGS'), n('LINE', 'ROOMS'),\n"
      "  n('LINE', 'DIMENSIONS') + n('TEXT', 'DIMENSIONS'), texts.length,\n"
      "  texts.map(t => t.text.replace(/ /g, '_')).join(','));\n").ok());
  std::string text;
  ASSERT_EQ(test::runCommand("NODE_PATH='" + modules + "' node " + script + " " + dir +
                                 "/plan.dxf 2>&1",
                             &text),
            0)
      << text;
  std::istringstream out(text);
  std::string layers, names;
  std::size_t walls = 0, opening = 0, rooms = 0, dims = 0, texts = 0;
  ASSERT_TRUE(out >> layers >> walls >> opening >> rooms >> dims >> texts >> names) << text;
  EXPECT_EQ(layers, "DIMENSIONS,OPENINGS,ROOMS,TEXT,WALLS");
  EXPECT_EQ(walls, n.walls);
  EXPECT_EQ(opening, n.openings);
  EXPECT_EQ(rooms, n.rooms);
  EXPECT_EQ(dims, n.dimensions);
  EXPECT_EQ(texts, plan.rooms.size());
  EXPECT_EQ(names, "Room_A_15.98_m2,Hall_13.56_m2");
}

}  // namespace
}  // namespace traverse::bim

namespace traverse::bim {
namespace {

PointCloud slabs(bool ceiling) {  // a floor (and a ceiling 2.5 m up) of 10 x 10 m, 2 cm apart
  PointCloud c;
  for (int i = 0; i < 500; ++i) {
    for (int j = 0; j < 500; ++j) {
      c.positions.emplace_back(0.02f * i, 0.02f * j, 0.0f);
      if (ceiling) c.positions.emplace_back(0.02f * i, 0.02f * j, 2.5f);
    }
  }
  return c;
}

// Bad input gets one clear sentence, never a crash or an empty plan called a plan.
TEST(FloorPlanInput, CloudsWithoutWallsFloorOrPointsAreRefused) {
  auto none = extractFloorPlan(PointCloud{}, {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message, "the cloud holds no points to make a floor plan of");
  auto noWalls = extractFloorPlan(slabs(true), {});
  ASSERT_FALSE(noWalls.ok());
  EXPECT_EQ(noWalls.error().message, "the cloud has no wall reaching its ceiling");
  auto floorOnly = extractFloorPlan(slabs(false), {});
  ASSERT_FALSE(floorOnly.ok());
  EXPECT_NE(floorOnly.error().message.find("under 1.5 m apart"), std::string::npos)
      << floorOnly.error().message;
  auto viewpoints = extractFloorPlan(slabs(true), {Eigen::Vector3f::Zero()});
  ASSERT_FALSE(viewpoints.ok());
  EXPECT_EQ(viewpoints.error().message, "there must be one viewpoint per point of the cloud");
  FloorPlanSettings s;
  s.maxThickness = 0.01;
  EXPECT_FALSE(extractFloorPlan(slabs(true), {}, s).ok());
}

}  // namespace
}  // namespace traverse::bim
