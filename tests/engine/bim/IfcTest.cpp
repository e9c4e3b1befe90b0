// The IFC4 model of a plan: our own check passes on it and catches broken files, and npm's
// web-ifc (the geometry referee) meshes every wall with its openings cut: its volume is the
// wall's box less the openings' boxes, its bounding box the plan's within 1 mm. The plans
// are the simulated seed buildings as drawn (the scene JSON's walls, doors and windows, and
// rooms from their named dimensions), so every expected figure is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "bim/IfcCheck.hpp"
#include "bim/IfcWriter.hpp"
#include "bim/PlanJson.hpp"
#include "core/AtomicFile.hpp"
#include "NpmReaders.hpp"
#include "sim/Scene.hpp"
#include "TestData.hpp"

namespace traverse::bim {
namespace {

Room rectangleRoom(const std::string& name, double x0, double y0, double x1, double y1, double h) {
  Room r;
  r.name = name;
  r.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  r.area = (x1 - x0) * (y1 - y0);
  r.perimeter = 2 * ((x1 - x0) + (y1 - y0));
  r.height = h;
  return r;
}

// The scene as a plan: its walls and openings (entrances are passages), these rooms.
FloorPlan scenePlan(const std::string& name, std::vector<Room> rooms) {
  FloorPlan plan;
  auto scene = sim::loadScene(name);
  EXPECT_TRUE(scene.ok());
  if (!scene) return plan;
  Storey st;
  st.floor = scene->floorZ;
  st.ceiling = scene->floorZ + scene->ceilingHeight;
  plan.storeys.push_back(st);
  for (const auto& w : scene->walls) {
    Wall wall;
    wall.start = w.from;
    wall.end = w.to;
    wall.thickness = w.thickness;
    wall.height = scene->ceilingHeight;
    for (const auto& o : w.openings) {
      Opening op;
      op.kind = o.kind == sim::Opening::Kind::Door     ? Opening::Kind::Door
                : o.kind == sim::Opening::Kind::Window ? Opening::Kind::Window
                                                       : Opening::Kind::Passage;
      op.offset = o.start;
      op.width = o.width;
      op.sill = o.sill;
      op.height = std::min(o.head, scene->ceilingHeight) - o.sill;
      wall.openings.push_back(op);
    }
    plan.walls.push_back(wall);
  }
  plan.rooms = std::move(rooms);
  for (const auto& b : scene->blocks) {
    if (b.surface != sim::SurfaceClass::Pillar) continue;
    Column c;
    c.polygon = {{b.min.x(), b.min.y()}, {b.max.x(), b.min.y()}, {b.max.x(), b.max.y()},
                 {b.min.x(), b.max.y()}};
    c.height = scene->ceilingHeight;
    plan.columns.push_back(c);
  }
  return plan;
}

std::string writeIfc(const FloorPlan& plan, const std::string& name) {
  IfcSettings s;
  s.fileName = name + ".ifc";
  auto text = planToIfc(plan, s);
  EXPECT_TRUE(text.ok()) << text.error().message;
  const std::string path = test::scratchDir() + "/" + name + ".ifc";
  EXPECT_TRUE(writeFileAtomically(path, text ? *text : std::string()).ok());
  return path;
}

struct Mesh {
  std::size_t triangles = 0;
  double volume = 0;
  Eigen::Vector3d lo, hi;
};

// web-ifc's meshes by type, in file order.
std::map<std::string, std::vector<Mesh>> webIfcMeshes(const std::string& ifc) {
  std::map<std::string, std::vector<Mesh>> out;
  const std::string modules = test::npmRootWith({"web-ifc"});
  if (modules.empty()) {
    ADD_FAILURE() << test::npmReaderMissing("npm's web-ifc");
    return out;
  }
  std::string text;
  const int rc = test::runCommand("NODE_PATH='" + modules + "' node " + test::sourceDir() +
                                      "/tests/interop/ifc_meshes.js '" + ifc + "' 2>&1",
                                  &text);
  EXPECT_EQ(rc, 0) << text;
  std::istringstream in(text);
  std::string type;
  long id = 0;
  Mesh m;
  while (in >> type >> id >> m.triangles >> m.volume >> m.lo.x() >> m.lo.y() >> m.lo.z() >>
         m.hi.x() >> m.hi.y() >> m.hi.z()) {
    out[type].push_back(m);
  }
  return out;
}

void checkModel(const FloorPlan& plan, const std::string& name) {
  const std::string ifc = writeIfc(plan, name);
  auto report = checkIfcFile(ifc);
  ASSERT_TRUE(report.ok()) << report.error().message;
  for (const auto& e : report->errors) ADD_FAILURE() << e;
  EXPECT_TRUE(report->warnings.empty());
  std::size_t openings = 0, fillings = 0;
  for (const auto& w : plan.walls) {
    openings += w.openings.size();
    for (const auto& o : w.openings) fillings += o.kind != Opening::Kind::Passage;
  }
  EXPECT_EQ(report->counts["IFCWALL"], plan.walls.size());
  EXPECT_EQ(report->counts["IFCOPENINGELEMENT"], openings);
  EXPECT_EQ(report->counts["IFCDOOR"] + report->counts["IFCWINDOW"], fillings);
  EXPECT_EQ(report->counts["IFCSPACE"], plan.rooms.size());
  EXPECT_EQ(report->counts["IFCSLAB"], 2 * plan.rooms.size());
  EXPECT_EQ(report->counts["IFCCOLUMN"], plan.columns.size());

  auto meshes = webIfcMeshes(ifc);
  const auto& walls = meshes["IFCWALL"];
  ASSERT_EQ(walls.size(), plan.walls.size());
  double worstVolume = 0, worstBox = 0;
  std::size_t cut = 0;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const auto& w = plan.walls[k];
    const double box = w.length() * w.thickness * w.height;
    double holes = 0;
    for (const auto& o : w.openings) holes += o.width * o.height * w.thickness;
    const double expected = box - holes;
    worstVolume = std::max(worstVolume, std::abs(walls[k].volume - expected));
    if (!w.openings.empty()) {
      ++cut;
      EXPECT_LT(walls[k].volume, box - 0.5 * holes) << "wall " << k << " is not cut";
    }
    EXPECT_NEAR(walls[k].volume, expected, 1e-4 * box + 1e-6) << "wall " << k;
    const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x());
    Eigen::Vector2d lo = w.start, hi = w.start;
    const Eigen::Vector2d half = n * (w.thickness / 2);
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(w.start + half), Eigen::Vector2d(w.start - half),
                                     Eigen::Vector2d(w.end + half), Eigen::Vector2d(w.end - half)}) {
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d elo(lo.x(), lo.y(), plan.storeys[0].floor);
    const Eigen::Vector3d ehi(hi.x(), hi.y(), plan.storeys[0].floor + w.height);
    worstBox = std::max({worstBox, (walls[k].lo - elo).cwiseAbs().maxCoeff(),
                         (walls[k].hi - ehi).cwiseAbs().maxCoeff()});
  }
  std::cout << name << ": " << walls.size() << " walls (" << cut << " with openings cut), "
            << "worst volume error " << worstVolume << " m3, worst bounding box error "
            << worstBox << " m; " << meshes["IFCDOOR"].size() << " doors, "
            << meshes["IFCWINDOW"].size() << " windows, " << meshes["IFCSPACE"].size()
            << " spaces meshed\n";
  EXPECT_LE(worstBox, 0.001);
  EXPECT_EQ(meshes["IFCSPACE"].size(), plan.rooms.size());
  for (std::size_t k = 0; k < meshes["IFCSPACE"].size() && k < plan.rooms.size(); ++k) {
    const auto& r = plan.rooms[k];
    EXPECT_NEAR(meshes["IFCSPACE"][k].volume, r.area * r.height, 1e-4 * r.area * r.height);
  }
}

TEST(Ifc, Lab13mModelPassesTheCheckAndWebIfcCutsItsOpenings) {
  checkModel(scenePlan("lab-13m", {rectangleRoom("Lab", 0, 0, 13.0, 5.5, 2.3)}), "lab-13m");
}

TEST(Ifc, Flat4RoomsModelPassesTheCheckAndWebIfcCutsItsOpenings) {
  checkModel(scenePlan("flat-4-rooms", {rectangleRoom("Room A", 0, 4.9, 4.7, 8.3, 2.6),
                                        rectangleRoom("Room B", 4.8, 4.9, 11.3, 8.3, 2.6),
                                        rectangleRoom("Room C", 0, 0, 4.5, 3.5, 2.6),
                                        rectangleRoom("Room D", 4.6, 0, 11.3, 3.5, 2.6),
                                        rectangleRoom("Hall", 0, 3.6, 11.3, 4.8, 2.6)}),
             "flat-4-rooms");
}

TEST(Ifc, Corridor55mModelPassesTheCheckAndWebIfcCutsItsOpenings) {
  checkModel(scenePlan("corridor-55m", {rectangleRoom("Room 1", 4.0, 4.55, 14.0, 10.55, 3.0),
                                        rectangleRoom("Room 2", 22.0, 4.55, 34.22, 10.55, 3.0)}),
             "corridor-55m");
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
  EXPECT_FALSE(broken(".METRE.", ".MILLIMETRE.").empty());        // no metre unit
  EXPECT_FALSE(broken(",.NOTDEFINED.);", ");").empty());          // an attribute short
  EXPECT_FALSE(broken("IFCRELVOIDSELEMENT", "IFCRELNESTS").empty());  // an unvoided opening
  EXPECT_FALSE(broken("IFCWALL('", "IFCWALL('!").empty());        // a bad GlobalId
  EXPECT_FALSE(checkIfc("not a STEP file").ok());
}

}  // namespace
}  // namespace traverse::bim
