// Scenes: the built-ins parse, reproduce their published dimensions on their geometry, and
// bad scene files give one clear sentence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "TestData.hpp"
#include "sim/RayCaster.hpp"
#include "sim/Scene.hpp"
#include "sim/SceneMesh.hpp"
#include "sim/Truth.hpp"

namespace traverse::sim {
namespace {

const char* kRequired[] = {"corridor-55m", "hall-glass",        "corridor-110m",
                           "corridor-room", "lab-13m",           "corridor-37m",
                           "flat-4-rooms",  "construction-site", "seminar-epochs"};

TEST(SceneTest, BuiltinScenesAreListedWithTheirRigs) {
  const auto list = builtinScenes();
  for (const char* name : kRequired) {
    auto it = std::find_if(list.begin(), list.end(), [&](const auto& s) { return s.name == name; });
    ASSERT_NE(it, list.end()) << name;
    EXPECT_FALSE(it->rigs.empty()) << name;
    EXPECT_FALSE(it->description.empty()) << name;
  }
}

TEST(SceneTest, EveryTruthDimensionMatchesTheGeometryToOneMillimetre) {
  for (const auto& summary : builtinScenes()) {
    auto base = loadScene(summary.name);
    ASSERT_TRUE(base.ok()) << base.error().message;
    for (int epoch = 1; epoch <= base->epochCount; ++epoch) {
      auto scene = sceneAtEpoch(*base, epoch);
      ASSERT_TRUE(scene.ok()) << scene.error().message;
      auto caster = RayCaster::create(buildSceneMesh(*scene));
      ASSERT_TRUE(caster.ok());
      const auto dims = measureTruth(*scene, **caster);
      ASSERT_GE(dims.size(), 3u) << summary.name;
      for (const auto& d : dims) {
        const std::string what = summary.name + " epoch " + std::to_string(epoch) + ": " +
                                 d.truth.name;
        ASSERT_TRUE(d.complete) << what;
        EXPECT_NEAR(d.measured, d.truth.value, 0.001) << what;
        if (d.truth.axis.z() == 0) {
          EXPECT_NEAR(d.from.z() - scene->floorZ, d.truth.height, 1e-4) << what;
        } else {  // vertical: measured on the vertical through `at`
          EXPECT_NEAR((d.from.head<2>() - d.truth.at).norm(), 0.0, 1e-4) << what;
        }
      }
    }
  }
}

// The smallest horizontal distance [m] from the path (sampled every 5 cm) to any surface,
// at `height` above the floor.
double pathClearance(const Scene& scene, const RayCaster& caster, double height) {
  double clearance = 1e9;
  for (std::size_t i = 0; i + 1 < scene.path.size(); ++i) {
    const Eigen::Vector2d a = scene.path[i], b = scene.path[i + 1];
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
      for (int r = 0; r < 36; ++r) {
        const double az = r * 3.14159265358979 / 18;
        const Ray ray{Eigen::Vector3f(p.x(), p.y(), scene.floorZ + height),
                      Eigen::Vector3f(std::cos(az), std::sin(az), 0), 5.0f, 0.0f};
        const Hit h = caster.cast(ray);
        if (h.hit()) clearance = std::min(clearance, static_cast<double>(h.distance));
      }
    }
  }
  return clearance;
}

TEST(SceneTest, PathsOfTheSeedScenesKeepClearOfWallsAndClutter) {
  // A platform drives these paths: 0.25 m from every wall, door jamb and stack, low (the
  // rovers' height) and at chest height.
  for (const char* name : {"flat-4-rooms", "construction-site", "seminar-epochs", "lab-13m"}) {
    auto base = loadScene(name);
    ASSERT_TRUE(base.ok());
    for (int epoch = 1; epoch <= base->epochCount; ++epoch) {
      auto scene = sceneAtEpoch(*base, epoch);
      auto caster = RayCaster::create(buildSceneMesh(*scene));
      ASSERT_TRUE(caster.ok());
      for (const double h : {0.1, 0.5, 1.2}) {
        EXPECT_GT(pathClearance(*scene, **caster, h), 0.25)
            << name << " epoch " << epoch << " at " << h << " m";
      }
    }
  }
}

TEST(SceneTest, PublishedCaseStudyDimensionsArePresent) {
  auto s = loadScene("corridor-55m");
  ASSERT_TRUE(s.ok());
  auto value = [&](const Scene& scene, const std::string& name) {
    for (const auto& t : scene.truth) {
      if (t.name == name) return t.value;
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(value(*s, "corridor length"), 55.79);
  EXPECT_DOUBLE_EQ(value(*s, "corridor width 1"), 4.35);
  EXPECT_DOUBLE_EQ(value(*s, "entrance 2"), 1.39);
  auto hall = loadScene("hall-glass");
  ASSERT_TRUE(hall.ok());
  EXPECT_DOUBLE_EQ(value(*hall, "hall length"), 24.57);
  EXPECT_DOUBLE_EQ(value(*hall, "hall width"), 14.94);
  auto lab = loadScene("lab-13m");
  ASSERT_TRUE(lab.ok());
  EXPECT_DOUBLE_EQ(value(*lab, "height"), 2.3);
  EXPECT_EQ(lab->rigs.front(), "rover-2d");
  auto site = loadScene("construction-site");
  ASSERT_TRUE(site.ok());
  EXPECT_DOUBLE_EQ(value(*site, "length"), 18.0);
  EXPECT_DOUBLE_EQ(value(*site, "width"), 12.0);
  EXPECT_DOUBLE_EQ(value(*site, "height"), 3.8);
  EXPECT_GE(site->blocks.size(), 12u);  // cluttered: columns, stacks, scaffold, wall
  auto flat = loadScene("flat-4-rooms");
  ASSERT_TRUE(flat.ok());
  EXPECT_DOUBLE_EQ(value(*flat, "room B length"), 6.5);  // seed 001's 650 cm
  for (const char* room : {"room A length", "room B width", "room C length", "room D width"}) {
    EXPECT_GT(value(*flat, room), 0.0) << room;
  }
  EXPECT_EQ(flat->rigs.front(), "static-pantilt");
  EXPECT_EQ(flat->stations.size(), 11u);  // two per room, three in the hall
  auto seminar = loadScene("seminar-epochs");
  ASSERT_TRUE(seminar.ok());
  EXPECT_EQ(seminar->rigs.front(), "hokuyo-3");
  EXPECT_EQ(seminar->epochCount, 2);
}

TEST(SceneTest, MeshHasEverySurfaceClassOfTheScene) {
  auto scene = loadScene("hall-glass");
  ASSERT_TRUE(scene.ok());
  const auto mesh = buildSceneMesh(*scene);
  auto count = [&](SurfaceClass c) {
    return std::count_if(mesh.quads.begin(), mesh.quads.end(),
                         [&](const Quad& q) { return q.surface == c; });
  };
  EXPECT_EQ(count(SurfaceClass::Floor), 6);
  EXPECT_EQ(count(SurfaceClass::Ceiling), 6);
  EXPECT_GT(count(SurfaceClass::Glass), 0);
  EXPECT_GT(count(SurfaceClass::Furniture), 0);
  EXPECT_GT(count(SurfaceClass::Wall), 0);
}

TEST(SceneTest, OpeningsAreHolesAtTheirHeight) {
  // A 4 m wall with a 1 m entrance from 1.5 m: a ray through the hole passes below the head
  // and is stopped above it.
  const std::string json = R"({"name": "t", "walls": [
      {"from": [0, 0], "to": [4, 0], "openings": [{"start": 1.5, "width": 1.0, "head": 2.0}]}],
      "path": [[0, 1], [1, 1]]})";
  auto scene = parseScene(json, "t.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  auto caster = RayCaster::create(buildSceneMesh(*scene));
  ASSERT_TRUE(caster.ok());
  const Eigen::Vector3f down(0, -1, 0);
  EXPECT_FALSE((*caster)->cast(Ray{{2.0f, 1.0f, 1.0f}, down, 0.95f, 0}).hit());
  const Hit wall = (*caster)->cast(Ray{{2.0f, 1.0f, 2.5f}, down, 5.0f, 0});
  ASSERT_TRUE(wall.hit());
  EXPECT_NEAR(wall.distance, 0.9, 1e-5);  // centre line at y=0, 0.2 m thick
  const Hit beside = (*caster)->cast(Ray{{1.0f, 1.0f, 1.0f}, down, 5.0f, 0});
  ASSERT_TRUE(beside.hit());
  EXPECT_EQ((*caster)->mesh().surfaceOfFace(beside.face), SurfaceClass::Wall);
}

TEST(SceneTest, BadScenesGiveOneSentenceNamingThePlace) {
  auto noWalls = parseScene(R"({"name": "x", "path": [[0,0],[1,0]]})", "x.json");
  ASSERT_FALSE(noWalls.ok());
  EXPECT_NE(noWalls.error().message.find("x.json"), std::string::npos);
  EXPECT_NE(noWalls.error().message.find("walls"), std::string::npos);

  auto tooWide = parseScene(R"({"name": "x", "path": [[0,0],[1,0]], "walls": [
      {"from": [0,0], "to": [2,0], "openings": [{"start": 1.5, "width": 1.0}]}]})", "x.json");
  ASSERT_FALSE(tooWide.ok());
  EXPECT_NE(tooWide.error().message.find("walls[0].openings[0]"), std::string::npos)
      << tooWide.error().message;

  auto badClass = parseScene(R"({"name": "x", "path": [[0,0],[1,0]], "walls": [
      {"from": [0,0], "to": [2,0], "surface": "marble"}]})", "x.json");
  ASSERT_FALSE(badClass.ok());
  EXPECT_NE(badClass.error().message.find("marble"), std::string::npos);

  auto notJson = parseScene("{\"name\": ", "x.json");
  ASSERT_FALSE(notJson.ok());
  EXPECT_EQ(notJson.error().kind, ErrorKind::Format);
  EXPECT_EQ(notJson.error().message.find('\n'), std::string::npos);

  auto unknown = loadScene("corridor-99m");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("corridor-55m"), std::string::npos);

  auto missing = loadScene(test::scratchDir() + "/none.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
}

TEST(SceneTest, SceneFilesLoadFromDisk) {
  const std::string path = test::sourceDir() + "/resources/scenes/corridor-37m.json";
  auto scene = loadScene(path);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  EXPECT_EQ(scene->name, "corridor-37m");
  EXPECT_DOUBLE_EQ(scene->ceilingHeight, 3.8);
}

}  // namespace
}  // namespace traverse::sim
