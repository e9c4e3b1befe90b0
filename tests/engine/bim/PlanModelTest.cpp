// The building model of a plan as meshes and as a 3-D print (issue 14 item 5, seed 003
// Fig 20). Exact cases first (a hand-made wall with four kinds of openings, an L-shaped
// room), then the simulated seed buildings as drawn (ScenePlans.hpp) written in every format
// and read back by assimp's importer (MeshChecks.hpp), then the print through the command
// line: watertight by CGAL's own checks and the plan's size at the scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "CliRun.hpp"
#include "MeshChecks.hpp"
#include "ScenePlans.hpp"
#include "TestData.hpp"
#include "bim/PlanJson.hpp"
#include "bim/PlanModel.hpp"
#include "core/AtomicFile.hpp"
#include "mesh/MeshFile.hpp"
#include "mesh/Watertight.hpp"

namespace traverse::bim {
namespace {

Opening opening(Opening::Kind kind, double offset, double width, double sill, double height) {
  Opening o;
  o.kind = kind, o.offset = offset, o.width = width, o.sill = sill, o.height = height;
  return o;
}

// A 5 m wall on a 3-4-5 diagonal: a door at its start, a window, a window up to the ceiling
// and a full-height passage at its end (the wall's last 0.8 m are air).
Wall diagonalWall() {
  Wall w;
  w.start = {1.0, 2.0};
  w.end = {4.0, 6.0};
  w.thickness = 0.2;
  w.height = 2.5;
  w.openings = {opening(Opening::Kind::Door, 0.0, 0.9, 0.0, 2.1),
                opening(Opening::Kind::Window, 1.5, 1.2, 0.9, 1.2),
                opening(Opening::Kind::Window, 3.0, 1.0, 0.9, 1.6),
                opening(Opening::Kind::Passage, 4.2, 0.8, 0.0, 2.5)};
  return w;
}

TEST(PlanModel, WallWithOpeningsIsAClosedSolidOfExactVolume) {
  const Wall w = diagonalWall();
  const auto m = wallSolid(w, 10.0, w.thickness);
  const auto edges = mesh::checkEdges(m);
  EXPECT_TRUE(edges.closed()) << edges.open << " open, " << edges.overused << " overused, "
                              << edges.misoriented << " misoriented";
  const auto solid = mesh::checkSolid(m);
  EXPECT_TRUE(solid.manifold);
  EXPECT_TRUE(solid.closed);
  EXPECT_FALSE(solid.selfIntersects);
  EXPECT_TRUE(solid.boundsVolume);
  const double expected = 5 * 2.5 * 0.2 - (0.9 * 2.1 + 1.2 * 1.2 + 1.0 * 1.6 + 0.8 * 2.5) * 0.2;
  EXPECT_NEAR(mesh::signedVolume(m), expected, 1e-12);
  const auto box = mesh::bounds(m);
  EXPECT_NEAR(box.min().z(), 10.0, 1e-12);
  EXPECT_NEAR(box.max().z(), 12.5, 1e-12);
  // Built from 0.5 m below the floor (a print's wall through its slab): the openings stay.
  const auto deep = wallSolid(w, 10.0, w.thickness, 0.5);
  EXPECT_TRUE(mesh::checkEdges(deep).closed());
  EXPECT_NEAR(mesh::signedVolume(deep), expected + 5 * 0.5 * 0.2, 1e-12);
}

// An L-shaped room (a concave corner for the ear clipping), one wall, one column.
FloorPlan lPlan() {
  FloorPlan plan;
  Storey st;
  st.floor = 1.5, st.ceiling = 4.0;
  plan.storeys.push_back(st);
  plan.walls.push_back(diagonalWall());
  Room r;
  r.name = "L & co";
  r.polygon = {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 5}, {0, 5}};
  r.area = 6 * 2 + 2 * 3;
  r.height = 2.5;
  plan.rooms.push_back(r);
  Column c;
  c.polygon = {{3, 3}, {3.3, 3}, {3.3, 3.4}, {3, 3.4}};
  c.height = 2.5;
  plan.columns.push_back(c);
  return plan;
}

TEST(PlanModel, ConcaveRoomSlabsAndColumnsAreClosedNamedAndExact) {
  const auto plan = lPlan();
  auto meshes = planMeshes(plan);
  ASSERT_TRUE(meshes.ok()) << meshes.error().message;
  ASSERT_EQ(meshes->size(), 4u);
  const std::vector<std::string> names = {"Wall 1", "Floor of L & co", "Ceiling of L & co",
                                          "Column 1"};
  const auto volumes = test::expectedVolumes(plan);
  for (std::size_t k = 0; k < meshes->size(); ++k) {
    const auto& m = (*meshes)[k];
    EXPECT_EQ(m.name, names[k]);
    EXPECT_TRUE(mesh::checkEdges(m).closed()) << m.name;
    EXPECT_TRUE(mesh::checkSolid(m).ok()) << m.name;
    EXPECT_NEAR(mesh::signedVolume(m), volumes[k], 1e-12) << m.name;
  }
  EXPECT_NEAR(volumes[1], 18 * 0.2, 1e-12);
  EXPECT_NEAR(mesh::bounds((*meshes)[1]).max().z(), 1.5, 1e-12);  // under the floor
  EXPECT_NEAR(mesh::bounds((*meshes)[2]).min().z(), 4.0, 1e-12);  // over the ceiling
  FloorPlan empty;
  EXPECT_FALSE(planMeshes(empty).ok());
}

TEST(PlanModel, SeedBuildingsReadBackClosedNamedWithTheirVolumes) {
  for (const char* scene : {"lab-13m", "flat-4-rooms", "corridor-55m"}) {
    SCOPED_TRACE(scene);
    test::checkMeshes(test::seedPlan(scene), scene);
  }
}

// The commands as a user calls them: every format in one call, and usage errors.
TEST(PlanModelCli, ExportWritesEveryMeshFormat) {
  const std::string dir = test::scratchDir();
  const auto plan = test::seedPlan("flat-4-rooms");
  ASSERT_TRUE(writeFileAtomically(dir + "/plan.json", planToJson(plan)).ok());
  const std::size_t elements = plan.walls.size() + 2 * plan.rooms.size() + plan.columns.size();
  auto r = test::traverseCli({"export", dir + "/plan.json", "--obj", dir + "/m.obj", "--gltf",
                              dir + "/m.gltf", "--glb", dir + "/m.glb", "--stl", dir + "/m.stl",
                              "--ply", dir + "/m.ply"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"OBJ", "glTF", "GLB", "STL", "PLY"}) {
    EXPECT_NE(r.out.find(std::string(f) + ": " + std::to_string(elements) + " elements"),
              std::string::npos)
        << r.out;
  }
  for (const char* f : {"m.obj", "m.gltf", "m.bin", "m.glb", "m.stl", "m.ply"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  auto gltf = mesh::readMeshes(dir + "/m.gltf");
  ASSERT_TRUE(gltf.ok()) << gltf.error().message;
  EXPECT_EQ(gltf->size(), elements);
  EXPECT_EQ(test::traverseCli({"export", dir + "/plan.json", "--stl", dir + "/m.obj"}).code, 2);
  EXPECT_EQ(test::traverseCli({"export", dir + "/plan.json", "--print", dir + "/p.obj"}).code, 2);
  EXPECT_EQ(
      test::traverseCli({"export", dir + "/plan.json", "--print", dir + "/p.stl", "--scale", "0"})
          .code,
      2);
  r = test::traverseCli({"export", dir + "/plan.json", "--obj", dir + "/missing/m.obj"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("traverse export: "), std::string::npos) << r.err;
}

// The plan's bounding box at 1:scale [mm]: walls' boxes, rooms, columns in x and y; from
// under the floor slab to the highest wall in z.
Eigen::Vector3d printedSize(const FloorPlan& plan, double scale, double minWall, double slab) {
  Eigen::AlignedBox2d box;
  double top = 0;
  const double mm = 1000.0 / scale;
  for (const auto& w : plan.walls) {
    const double t = std::max(w.thickness, minWall / mm);
    const Eigen::Vector2d u = w.direction(), h = Eigen::Vector2d(-u.y(), u.x()) * (t / 2);
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(w.start - h), Eigen::Vector2d(w.start + h),
                                     Eigen::Vector2d(w.end - h), Eigen::Vector2d(w.end + h)}) {
      box.extend(p);
    }
    top = std::max(top, w.height);
  }
  for (const auto& r : plan.rooms) {
    for (const auto& p : r.polygon) box.extend(p);
  }
  for (const auto& c : plan.columns) {
    for (const auto& p : c.polygon) box.extend(p);
  }
  const Eigen::Vector2d s = box.sizes() * mm;
  return {s.x(), s.y(), (top + std::max(slab, minWall / mm)) * mm};
}

// Every opening stays open in the print: a line across the wall through its middle crosses
// nothing; through the wall beside it, the wall's two faces at least.
void checkOpeningsKept(const FloorPlan& plan, const mesh::TriangleMesh& print, double scale,
                       const Eigen::Vector3d& lo, double minWall) {
  const double mm = 1000.0 / scale;
  const auto at = [&](const Eigen::Vector2d& p, double z) {
    return Eigen::Vector3d((p.x() - lo.x()) * mm, (p.y() - lo.y()) * mm, (z - lo.z()) * mm);
  };
  const double floor = plan.storeys.front().floor;
  std::size_t open = 0, openings = 0;
  for (const auto& w : plan.walls) {
    const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x());
    const Eigen::Vector2d reach = n * (std::max(w.thickness, minWall / mm) / 2 + 0.1);
    for (const auto& o : w.openings) {
      const Eigen::Vector2d c = w.start + u * (o.offset + o.width / 2);
      const double z = floor + o.sill + o.height / 2;
      const std::size_t hits = mesh::segmentCrossings(print, at(c - reach, z), at(c + reach, z));
      EXPECT_EQ(hits, 0u) << openingKindName(o.kind) << " at " << o.offset << " m is closed";
      open += hits == 0;
      ++openings;
    }
    // A solid part of the wall: the middle of the longest stretch between openings (away
    // from the corners, where the walls overlap).
    std::vector<std::pair<double, double>> spans;
    for (const auto& o : w.openings) spans.emplace_back(o.offset, o.offset + o.width);
    std::sort(spans.begin(), spans.end());
    double from = 0, best = -1, x = 0;
    for (const auto& [a, b] : spans) {
      if (a - from > best) best = a - from, x = (from + a) / 2;
      from = std::max(from, b);
    }
    if (w.length() - from > best) x = (from + w.length()) / 2;
    const Eigen::Vector2d c = w.start + u * x;
    const double z = floor + w.height / 2;
    EXPECT_GE(mesh::segmentCrossings(print, at(c - reach, z), at(c + reach, z)), 2u)
        << "at " << x << " m";
  }
  std::cout << "  " << open << " of " << openings << " openings open in the print\n";
}

// The print as the command writes it, read back from its STL: CGAL says it is closed, free of
// self-intersections and bounds a volume, and its size is the plan's at the scale.
void checkPrint(const FloorPlan& plan, const std::string& name, double scale, double minWall,
                std::string& out) {
  const std::string dir = test::scratchDir();
  ASSERT_TRUE(writeFileAtomically(dir + "/" + name + ".json", planToJson(plan)).ok());
  const std::string stl = dir + "/" + name + "-print.stl";
  auto r = test::traverseCli({"export", dir + "/" + name + ".json", "--print", stl, "--scale",
                              std::to_string(scale), "--min-wall", std::to_string(minWall)});
  ASSERT_EQ(r.code, 0) << r.err;
  out = r.out;
  std::cout << name << ": " << r.out;
  EXPECT_NE(r.out.find("closed yes, self-intersections none, bounds a volume yes"),
            std::string::npos)
      << r.out;
  auto back = mesh::readMeshes(stl);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), 1u);
  const auto m = mesh::welded(back->front());
  const auto check = mesh::checkSolid(m);
  EXPECT_TRUE(check.manifold);
  EXPECT_TRUE(check.closed);
  EXPECT_FALSE(check.selfIntersects);
  EXPECT_TRUE(check.boundsVolume);
  EXPECT_TRUE(mesh::checkEdges(m).closed());
  const Eigen::Vector3d size = mesh::bounds(m).sizes();
  const Eigen::Vector3d expected = printedSize(plan, scale, minWall, PrintSettings{}.slabThickness);
  std::cout << "  " << std::filesystem::file_size(stl) << " B; size " << size.transpose()
            << " mm, the plan's " << expected.transpose() << " mm\n";
  // The wrap lies outside the parts within its 0.1 mm offset: 0.2 mm per axis at most
  // (measured 0.2 on lab-13m); the bound is 0.5 mm.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(size[k], expected[k], 0.5) << "axis " << k;
  // The print's origin is the parts' lowest corner less the wrap's growth (half the excess).
  Eigen::AlignedBox2d box;
  for (const auto& w : plan.walls) {
    const double t = std::max(w.thickness, minWall * scale / 1000);
    const Eigen::Vector2d u = w.direction(), h = Eigen::Vector2d(-u.y(), u.x()) * (t / 2);
    box.extend(Eigen::Vector2d(w.start - h)), box.extend(Eigen::Vector2d(w.start + h));
    box.extend(Eigen::Vector2d(w.end - h)), box.extend(Eigen::Vector2d(w.end + h));
  }
  for (const auto& room : plan.rooms) {
    for (const auto& p : room.polygon) box.extend(p);
  }
  const double slab = std::max(PrintSettings{}.slabThickness, minWall * scale / 1000);
  const Eigen::Vector3d growth = (size - expected) / 2 * scale / 1000;
  const Eigen::Vector3d lo(box.min().x() - growth.x(), box.min().y() - growth.y(),
                           plan.storeys.front().floor - slab - growth.z());
  checkOpeningsKept(plan, m, scale, lo, minWall);
}

TEST(PlanPrint, Lab13mAtOneToHundredIsWatertightAndToScale) {
  std::string out;
  checkPrint(test::seedPlan("lab-13m"), "lab-13m", 100, 1.0, out);
  EXPECT_NE(out.find(" 0 walls thickened"), std::string::npos) << out;
}

// Walls 8 cm thick are 0.8 mm at 1:100; with a 3 mm printer minimum they print 0.3 m wide
// (about their axis), which the print's outer size shows: 2.2 mm more than the plan's.
TEST(PlanPrint, ThinWallsAreThickenedToThePrintersMinimum) {
  FloorPlan plan;
  Storey st;
  st.ceiling = 2.4;
  plan.storeys.push_back(st);
  const Eigen::Vector2d c[] = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  for (int k = 0; k < 4; ++k) {
    Wall w;
    w.start = c[k], w.end = c[(k + 1) % 4];
    w.thickness = 0.08;
    w.height = 2.4;
    plan.walls.push_back(w);
  }
  plan.walls[0].openings.push_back(opening(Opening::Kind::Door, 1.0, 0.9, 0.0, 2.0));
  plan.walls[1].openings.push_back(opening(Opening::Kind::Window, 1.0, 1.0, 0.9, 1.0));
  plan.rooms.push_back(test::rectangleRoom("Box", 0.04, 0.04, 3.96, 2.96, 2.4));
  std::string out;
  checkPrint(plan, "box", 100, 3.0, out);
  EXPECT_NE(out.find("4 walls thickened to 3.0 mm"), std::string::npos) << out;
}

}  // namespace
}  // namespace traverse::bim
