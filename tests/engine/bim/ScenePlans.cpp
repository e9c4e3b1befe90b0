#include "ScenePlans.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "sim/Scene.hpp"

namespace traverse::test {

using namespace traverse::bim;

Room rectangleRoom(const std::string& name, double x0, double y0, double x1, double y1, double h) {
  Room r;
  r.name = name;
  r.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  r.area = (x1 - x0) * (y1 - y0);
  r.perimeter = 2 * ((x1 - x0) + (y1 - y0));
  r.height = h;
  return r;
}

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
    c.polygon = {{b.min.x(), b.min.y()},
                 {b.max.x(), b.min.y()},
                 {b.max.x(), b.max.y()},
                 {b.min.x(), b.max.y()}};
    c.height = scene->ceilingHeight;
    plan.columns.push_back(c);
  }
  return plan;
}

FloorPlan seedPlan(const std::string& scene) {
  if (scene == "lab-13m") return scenePlan(scene, {rectangleRoom("Lab", 0, 0, 13.0, 5.5, 2.3)});
  if (scene == "flat-4-rooms") {
    return scenePlan(scene, {rectangleRoom("Room A", 0, 4.9, 4.7, 8.3, 2.6),
                             rectangleRoom("Room B", 4.8, 4.9, 11.3, 8.3, 2.6),
                             rectangleRoom("Room C", 0, 0, 4.5, 3.5, 2.6),
                             rectangleRoom("Room D", 4.6, 0, 11.3, 3.5, 2.6),
                             rectangleRoom("Hall", 0, 3.6, 11.3, 4.8, 2.6)});
  }
  if (scene == "corridor-55m") {
    return scenePlan(scene, {rectangleRoom("Room 1", 4.0, 4.55, 14.0, 10.55, 3.0),
                             rectangleRoom("Room 2", 22.0, 4.55, 34.22, 10.55, 3.0)});
  }
  ADD_FAILURE() << "no seed plan for " << scene;
  return {};
}

}  // namespace traverse::test
