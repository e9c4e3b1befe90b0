// IFC design models read through IFC++ (mesh::readIfc): our own export of lab-13m reads back
// with every wall's openings cut (its volume the wall's box less its openings', its bounding
// box the plan's), and the real IfcOpenHouse (millimetres, IfcOpenShell) gives the elements
// and the volumes and boxes npm's web-ifc gives. Bad files: one sentence, no crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <clocale>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "MeshChecks.hpp"
#include "ModelChecks.hpp"
#include "ScenePlans.hpp"
#include "TestData.hpp"
#include "core/AtomicFile.hpp"
#include "mesh/IfcModel.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::mesh {
namespace {

const std::string kHouse = "ifc/IfcOpenHouse_ifcopenshell_ifc4.ifc";
const std::string kHeader =
    "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
    "FILE_NAME('x.ifc','2026-01-01T00:00:00',(''),(''),'','','');\nFILE_SCHEMA(('IFC4'));\n"
    "ENDSEC;\nDATA;\n";

std::map<std::string, std::size_t> countTypes(const IfcModel& m) {
  std::map<std::string, std::size_t> out;
  for (const auto& e : m.elements) ++out[e.type];
  return out;
}

// The plan written by our IFC writer and read back: its elements, every wall closed with its
// openings cut, in metres, outward; returns the model (empty on failure).
IfcModel roundTrip(const bim::FloorPlan& plan, const std::string& name) {
  const std::string before = std::setlocale(LC_CTYPE, nullptr);
  auto m = readIfc(test::writeIfc(plan, name));
  EXPECT_EQ(std::setlocale(LC_CTYPE, nullptr), before);  // IFC++'s UTF-8 locale undone
  EXPECT_TRUE(m.ok()) << m.error().message;
  if (!m) return {};
  EXPECT_TRUE(m->warnings.empty()) << m->warnings.front();
  EXPECT_EQ(m->metresPerUnit, 1.0);
  std::size_t doors = 0, windows = 0;
  for (const auto& w : plan.walls) {
    for (const auto& o : w.openings) {
      doors += o.kind == bim::Opening::Kind::Door;
      windows += o.kind == bim::Opening::Kind::Window;
    }
  }
  auto types = countTypes(*m);
  EXPECT_EQ(types["IfcWall"], plan.walls.size());
  EXPECT_EQ(types["IfcDoor"], doors);
  EXPECT_EQ(types["IfcWindow"], windows);
  EXPECT_EQ(types["IfcSlab"], 2 * plan.rooms.size());
  EXPECT_EQ(types["IfcColumn"], plan.columns.size());
  EXPECT_EQ(m->elements.size(), plan.walls.size() + doors + windows + 2 * plan.rooms.size() +
                                    plan.columns.size());  // no space, no opening

  // Walls in file order (the plan's): closed, the box less the openings, the plan's box.
  // Measured over the three seeds: worst volume error 5.2e-14 m3, worst box error 7.1e-15 m
  // (bounds 1e-6 of the box, 1 mm as for web-ifc).
  double worstVolume = 0, worstBox = 0;
  std::size_t k = 0, cut = 0;
  for (const auto& e : m->elements) {
    if (e.type != "IfcWall") continue;
    const auto& w = plan.walls.at(k);
    SCOPED_TRACE(e.mesh.name);
    EXPECT_EQ(e.mesh.name, "Wall " + std::to_string(++k));
    EXPECT_TRUE(e.closed);
    EXPECT_TRUE(checkEdges(welded(e.mesh)).closed());
    EXPECT_EQ(e.openings, w.openings.size());
    const double box = w.length() * w.thickness * w.height;
    const double volume = signedVolume(e.mesh);
    EXPECT_NEAR(volume, test::wallVolume(w), 1e-6 * box);
    cut += !w.openings.empty() && volume < box - 1e-3;
    worstVolume = std::max(worstVolume, std::abs(volume - test::wallVolume(w)));
    const auto expected = test::wallBox(w, plan.storeys[0].floor), got = bounds(e.mesh);
    worstBox = std::max({worstBox, (got.min() - expected.min()).cwiseAbs().maxCoeff(),
                         (got.max() - expected.max()).cwiseAbs().maxCoeff()});
  }
  std::cout << name << " through IFC++: " << m->elements.size() << " elements, " << k << " walls ("
            << cut << " cut), worst volume error " << worstVolume << " m3, worst box error "
            << worstBox << " m\n";
  EXPECT_LE(worstBox, 0.001);
  // Doors and windows: closed leaves, named for the labelling.
  for (const auto& e : m->elements) {
    if (e.type != "IfcDoor" && e.type != "IfcWindow") continue;
    EXPECT_TRUE(e.closed) << e.mesh.name;
    EXPECT_GT(signedVolume(e.mesh), 0.0) << e.mesh.name;
    EXPECT_EQ(e.mesh.name.rfind(e.type == "IfcDoor" ? "Door " : "Window ", 0), 0u) << e.mesh.name;
  }
  // Everything in metres, outward: the same volumes as the OBJ export of the same plan.
  const auto volumes = test::expectedVolumes(plan);
  double total = 0, expectedTotal = 0;
  for (const auto& e : m->elements) {
    if (e.type != "IfcDoor" && e.type != "IfcWindow") total += signedVolume(e.mesh);
  }
  for (double v : volumes) expectedTotal += v;
  EXPECT_NEAR(total, expectedTotal, 1e-6 * expectedTotal);
  return std::move(*m);
}

TEST(IfcModel, OurLab13mModelReadsBackWithItsOpeningsCut) {
  auto plan = test::seedPlan("lab-13m");
  ASSERT_EQ(plan.rooms.size(), 1u);
  plan.rooms[0].name = "Lab Süd";  // written as \X2\, decoded by IFC++, back in UTF-8
  const auto m = roundTrip(plan, "lab-13m");
  std::vector<std::string> names;
  for (const auto& e : m.elements) names.push_back(e.mesh.name);
  for (const char* n :
       {"Floor of Lab Süd", "Ceiling of Lab Süd", "Column 4", "Door 1", "Window 3"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(IfcModel, OurFlat4RoomsAndCorridor55mModelsReadBackWithTheirOpeningsCut) {
  for (const char* scene : {"flat-4-rooms", "corridor-55m"}) {
    SCOPED_TRACE(scene);
    const auto t0 = std::chrono::steady_clock::now();
    const auto m = roundTrip(test::seedPlan(scene), scene);
    std::cout << scene << ": read in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s\n";
    EXPECT_FALSE(m.elements.empty());
  }
}

// IfcOpenHouse: 4 IfcWallStandardCase (3 with openings), 2 roof IfcSlab, 1 IfcFooting,
// 1 IfcStairFlight, 1 IfcDoor and 5 IfcWindow made of 4 IfcMember and an IfcPlate each.
TEST(IfcModel, IfcOpenHouseGivesWebIfcsElements) {
  const auto t0 = std::chrono::steady_clock::now();
  auto m = readIfc(test::realData(kHouse));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_TRUE(m->warnings.empty()) << m->warnings.front();
  EXPECT_DOUBLE_EQ(m->metresPerUnit, 0.001);
  EXPECT_EQ(m->products, 40u);  // the 14 elements and the windows' 25 parts, the roof
  const std::map<std::string, std::size_t> expected = {
      {"IfcWallStandardCase", 4}, {"IfcSlab", 2}, {"IfcFooting", 1},
      {"IfcStairFlight", 1},      {"IfcDoor", 1}, {"IfcWindow", 5}};
  EXPECT_EQ(countTypes(*m), expected);
  std::size_t openings = 0;
  for (const auto& e : m->elements) {
    SCOPED_TRACE(e.mesh.name);
    openings += e.openings;
    EXPECT_TRUE(e.closed);  // every solid: a door's or window's parts touch, so not as one
    if (e.type.find("Wall") != std::string::npos) {
      EXPECT_TRUE(checkEdges(welded(e.mesh)).closed());
    }
  }
  EXPECT_EQ(openings, 4u);

  auto web = test::webIfcMeshes(test::realData(kHouse));
  std::map<long, test::WebIfcMesh> byId;
  test::WebIfcMesh parts;  // the windows' members and plates, together
  parts.lo.setConstant(1e300), parts.hi.setConstant(-1e300);
  for (const auto& [type, list] : web) {
    for (const auto& w : list) {
      byId[w.id] = w;
      if (type == "IFCMEMBER" || type == "IFCPLATE") {
        parts.volume += w.volume;
        parts.lo = parts.lo.cwiseMin(w.lo), parts.hi = parts.hi.cwiseMax(w.hi);
      }
    }
  }
  // Per element with a body of its own, and the five windows against their parts. Measured:
  // worst volume difference 3.3e-8 m3, worst box difference 3.7e-7 m (web-ifc prints 6 decimals);
  // bounds 1e-5 m3 and 1e-5 m.
  double worstVolume = 0, worstBox = 0, windows = 0;
  Eigen::AlignedBox3d windowBox;
  for (const auto& e : m->elements) {
    SCOPED_TRACE(e.mesh.name);
    const double v = signedVolume(e.mesh);
    const auto b = bounds(e.mesh);
    if (e.type == "IfcWindow") {
      windows += v, windowBox.extend(b);
      continue;
    }
    ASSERT_EQ(byId.count(e.entityId), 1u) << "web-ifc did not mesh #" << e.entityId;
    const auto& w = byId[e.entityId];
    worstVolume = std::max(worstVolume, std::abs(v - w.volume));
    worstBox = std::max(
        {worstBox, (b.min() - w.lo).cwiseAbs().maxCoeff(), (b.max() - w.hi).cwiseAbs().maxCoeff()});
    if (e.openings > 0) {  // cut: less than its uncut self (web-ifc's volume equals it)
      EXPECT_LT(v, 0.99 * b.volume()) << "not cut";
    }
  }
  worstVolume = std::max(worstVolume, std::abs(windows - parts.volume));
  worstBox = std::max({worstBox, (windowBox.min() - parts.lo).cwiseAbs().maxCoeff(),
                       (windowBox.max() - parts.hi).cwiseAbs().maxCoeff()});
  std::cout << "IfcOpenHouse through IFC++: " << m->elements.size() << " elements in " << seconds
            << " s; against web-ifc: worst volume difference " << worstVolume
            << " m3, worst box difference " << worstBox << " m\n";
  EXPECT_LT(worstVolume, 1e-5);
  EXPECT_LT(worstBox, 1e-5);
  // The names the labelling reads.
  std::vector<std::string> names;
  for (const auto& e : m->elements) names.push_back(e.mesh.name);
  for (const char* n : {"South wall", "North wall", "East wall", "West wall", "Door 1", "Window 1",
                        "Window 5", "Footing 1", "Stair flight 1", "South roof"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

// Bad files: one sentence each (no line break), never a crash.
TEST(IfcModel, BadFilesGiveOneSentence) {
  const std::string dir = test::scratchDir();
  std::ifstream in(test::realData(kHouse), std::ios::binary);
  std::stringstream house;
  house << in.rdbuf();
  const std::string text = house.str();
  ASSERT_GT(text.size(), 100000u);
  const std::map<std::string, std::pair<std::string, std::string>> files = {
      {"text.ifc", {"a shopping list\nmilk\n", "is no IFC file"}},
      {"truncated.ifc", {text.substr(0, text.size() / 2), "is truncated"}},
      {"header-only.ifc", {kHeader + "ENDSEC;\nEND-ISO-10303-21;\n", "IFC++ read no IFC entity"}},
      {"no-geometry.ifc",
       {kHeader + "#1=IFCPROJECT('0YvctVUKr0kugbFTf53O9L',$,'P',$,$,$,$,$,$);\n"
                  "#2=IFCWALL('1YvctVUKr0kugbFTf53O9L',$,'Wall',$,$,$,$,$,.NOTDEFINED.);\n"
                  "ENDSEC;\nEND-ISO-10303-21;\n",
        "holds no element geometry"}},
      // The person given #2322, the number of the site's open shell: a mutated copy with
      // this and other repeats crashed IFC++'s FaceConverter before the check.
      {"repeated-id.ifc",
       {std::string(text).replace(text.find("#1=IFCPERSON"), 3, "#2322="),
        "holds instance #2322 twice"}},
      {"garbage.ifc",
       {kHeader + "#1=IFCWALL(((((;\n#2=12;\n#x=IFCSLAB('a');\n"
                  "ENDSEC;\nEND-ISO-10303-21;\n",
        ""}}};
  for (const auto& [name, content] : files) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    ASSERT_TRUE(writeFileAtomically(path, content.first).ok());
    auto m = readModel(path);
    ASSERT_FALSE(m.ok());
    const auto& msg = m.error().message;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(content.second), std::string::npos) << msg;
  }
  // An opening whose placement is a reference of the wrong type (IFC++ reads none; its
  // converter crashed on it): read, that opening not cut, a warning says so.
  const std::string from = "IFCOPENINGELEMENT('1RBjKX3ZvFfwXeqVcf3G6M',#5,$,$,$,#310,";
  ASSERT_NE(text.find(from), std::string::npos);
  std::string unplaced = text;
  unplaced.replace(unplaced.find(from), from.size(),
                   "IFCOPENINGELEMENT('1RBjKX3ZvFfwXeqVcf3G6M',#5,$,$,$,#1909,");
  ASSERT_TRUE(writeFileAtomically(dir + "/unplaced.ifc", unplaced).ok());
  auto read = readIfc(dir + "/unplaced.ifc");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->elements.size(), 14u);
  ASSERT_FALSE(read->warnings.empty());
  EXPECT_NE(read->warnings.front().find("1 opening(s) without a placement are not cut (#311)"),
            std::string::npos)
      << read->warnings.front();

  auto missing = readModel(dir + "/missing.ifc");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("cannot be read"), std::string::npos);
  // A scale is applied after the file's unit.
  auto half = readIfcModel(test::realData(kHouse), 0.5);
  ASSERT_TRUE(half.ok());
  Eigen::AlignedBox3d box;
  for (const auto& mesh : *half) box.extend(bounds(mesh));
  EXPECT_NEAR(box.sizes().x(), 0.5 * 10.65, 1e-9);  // -5.1 (roof) .. 5.55 (stair) m
}

}  // namespace
}  // namespace traverse::mesh
