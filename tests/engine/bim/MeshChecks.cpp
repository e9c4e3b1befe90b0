#include "MeshChecks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include "TestData.hpp"
#include "bim/PlanModel.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::test {

using namespace traverse::bim;

namespace {

double shoelace(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % p.size()];
    a += q.x() * r.y() - r.x() * q.y();
  }
  return std::abs(a) / 2;
}

}  // namespace

std::vector<double> expectedVolumes(const FloorPlan& plan) {
  std::vector<double> v;
  for (const auto& w : plan.walls) {
    double holes = 0;
    for (const auto& o : w.openings) holes += o.width * o.height * w.thickness;
    v.push_back(w.length() * w.height * w.thickness - holes);
  }
  const double slab = ModelSettings{}.slabThickness;
  for (const auto& r : plan.rooms) {
    v.push_back(shoelace(r.polygon) * slab);
    v.push_back(shoelace(r.polygon) * slab);
  }
  for (const auto& c : plan.columns) v.push_back(shoelace(c.polygon) * c.height);
  return v;
}

void checkMeshes(const FloorPlan& plan, const std::string& name) {
  auto model = planMeshes(plan);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const auto volumes = expectedVolumes(plan);
  ASSERT_EQ(model->size(), plan.walls.size() + 2 * plan.rooms.size() + plan.columns.size());
  ASSERT_EQ(volumes.size(), model->size());
  double total = 0;
  std::size_t triangles = 0;
  for (std::size_t k = 0; k < model->size(); ++k) {
    total += volumes[k];
    triangles += (*model)[k].triangles.size();
  }
  const std::string dir = testScratchDir("meshes");
  std::cout << name << ": " << model->size() << " elements, " << triangles << " triangles;";
  for (const char* ext : {"obj", "gltf", "glb", "stl", "ply"}) {
    const std::string path = dir + "/" + name + "." + ext;
    const auto st = mesh::writeMeshes(path, *model);
    ASSERT_TRUE(st.ok()) << st.error().message;
    auto back = mesh::readMeshes(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    std::cout << ' ' << ext << ' ' << std::filesystem::file_size(path) << " B";
    const bool joined = std::string(ext) == "stl" || std::string(ext) == "ply";
    if (joined) {  // one mesh of every element's triangles: the total volume
      ASSERT_EQ(back->size(), 1u) << path;
      const auto all = mesh::welded(back->front());
      EXPECT_EQ(all.triangles.size(), triangles) << path;
      EXPECT_NEAR(mesh::signedVolume(all), total, 1e-3 * total) << path;
      continue;
    }
    ASSERT_EQ(back->size(), model->size()) << path;
    std::map<std::string, const mesh::TriangleMesh*> byName;
    for (const auto& m : *back) byName[m.name] = &m;
    double worst = 0;
    for (std::size_t k = 0; k < model->size(); ++k) {
      const std::string& element = (*model)[k].name;
      ASSERT_EQ(byName.count(element), 1u) << path << " has no mesh named " << element;
      const auto m = mesh::welded(*byName[element]);
      const auto edges = mesh::checkEdges(m);
      EXPECT_TRUE(edges.closed()) << path << " " << element << ": " << edges.open << " open, "
                                  << edges.overused << " overused, " << edges.misoriented
                                  << " misoriented edges";
      const double v = mesh::signedVolume(m);
      worst = std::max(worst, std::abs(v - volumes[k]) / volumes[k]);
      EXPECT_NEAR(v, volumes[k], 1e-3 * volumes[k]) << path << " " << element;
    }
    std::cout << " (worst volume error " << worst * 100 << " %)";
  }
  std::cout << '\n';
}

}  // namespace traverse::test
