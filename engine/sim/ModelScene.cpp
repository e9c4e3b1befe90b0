#include "sim/ModelScene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "mesh/MeshFile.hpp"
#include "sim/SceneMesh.hpp"
#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

constexpr double kLevelStep = 0.01;  // [m] height bins of the floor search
constexpr double kLevelShare = 0.3;  // of the largest level's area
constexpr double kFacingUp = 0.9;    // |n.z| of a horizontal face

bool contains(const std::string& lower, const char* word) {
  return lower.find(word) != std::string::npos;
}

// The area of the horizontal faces per 1 cm level, facing up and facing down.
struct Levels {
  std::map<long, double> up, down;  // level index -> area
};

// The lowest level (of `from` and above) holding kLevelShare of the largest level's area.
double lowestLargeLevel(const std::map<long, double>& levels, double from) {
  double largest = 0;
  for (const auto& [k, a] : levels) largest = std::max(largest, a);
  for (const auto& [k, a] : levels) {
    if (k * kLevelStep >= from && a >= kLevelShare * largest) return k * kLevelStep;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The default walk: along the box's longer horizontal axis through the middle of the other.
std::vector<Eigen::Vector2d> defaultWalk(const Eigen::AlignedBox3d& box) {
  const Eigen::Vector2d lo = box.min().head<2>(), hi = box.max().head<2>();
  const Eigen::Vector2d mid = (lo + hi) / 2;
  const int axis = (hi - lo).x() >= (hi - lo).y() ? 0 : 1;
  Eigen::Vector2d a = mid, b = mid;
  a[axis] = lo[axis] + 0.1 * (hi - lo)[axis];
  b[axis] = lo[axis] + 0.9 * (hi - lo)[axis];
  return {a, b};
}

}  // namespace

SurfaceClass modelSurface(const std::string& name, const Eigen::Vector3d& normal) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (contains(lower, "door")) return SurfaceClass::Door;
  if (contains(lower, "window")) return SurfaceClass::Window;
  if (contains(lower, "glass") || contains(lower, "glazing")) return SurfaceClass::Glass;
  if (contains(lower, "column") || contains(lower, "pillar")) return SurfaceClass::Pillar;
  if (contains(lower, "furniture")) return SurfaceClass::Furniture;
  if (normal.z() > kFacingUp) return SurfaceClass::Floor;
  if (normal.z() < -kFacingUp) return SurfaceClass::Ceiling;
  return SurfaceClass::Wall;
}

Result<ModelScene> modelScene(const std::vector<mesh::TriangleMesh>& meshes,
                              const std::string& name, const ModelSceneSettings& settings) {
  ModelScene out;
  auto surfaces = std::make_shared<SceneMesh>();
  Levels levels;
  for (const auto& m : meshes) {
    if (!m.triangles.empty()) ++out.elements;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices[t[0]];
      const Eigen::Vector3d u = m.vertices[t[1]] - a, v = m.vertices[t[2]] - a;
      const Eigen::Vector3d cross = u.cross(v);
      if (mesh::isDegenerate(cross)) continue;
      Quad face{a, u, v, modelSurface(m.name, cross.normalized())};
      face.triangle = true;
      face.twoSided = true;
      surfaces->quads.push_back(face);
      out.bounds.extend(a).extend(a + u).extend(a + v);
      const double nz = cross.normalized().z(), area = cross.norm() / 2;
      const long level = std::lround((a.z() + (u.z() + v.z()) / 3) / kLevelStep);
      if (nz > kFacingUp) levels.up[level] += area;
      if (nz < -kFacingUp) levels.down[level] += area;
    }
  }
  if (surfaces->quads.empty()) return Error::invalid(name + ": holds no triangle with an area");
  out.faces = surfaces->quads.size();
  Scene& s = out.scene;
  s.name = name;
  s.description = "design model " + name;
  s.source = "model file";
  s.rigs = simulatedRigs();
  s.floorZ = std::isnan(settings.floorZ) ? lowestLargeLevel(levels.up, -1e300) : settings.floorZ;
  if (std::isnan(s.floorZ)) {
    s.floorZ = out.bounds.min().z();
    out.warnings.push_back(name +
                           " has no horizontal face facing up: the floor is taken at its "
                           "lowest point (give --floor Z)");
  }
  const double ceiling = lowestLargeLevel(levels.down, s.floorZ + 0.5);
  s.ceilingHeight = std::isnan(ceiling) ? out.bounds.max().z() - s.floorZ : ceiling - s.floorZ;
  if (settings.path.empty()) {
    s.path = defaultWalk(out.bounds);
    out.defaultPath = true;
  } else {
    auto walk = loadScenePath(settings.path);
    if (!walk) return walk.error();
    s.path = walk->path;
    s.stations = walk->stations;
  }
  for (const auto& p : s.path) {
    if ((p.array() < out.bounds.min().head<2>().array()).any() ||
        (p.array() > out.bounds.max().head<2>().array()).any()) {
      out.warnings.push_back("the walk leaves " + name +
                             "'s box (was it drawn for another model, or another unit?)");
      break;
    }
  }
  if (auto w = mesh::metreWarning(out.bounds, name, "--model-scale"); !w.empty()) {
    out.warnings.push_back(w);
  }
  s.surfaces = std::move(surfaces);
  return out;
}

Result<ModelScene> loadModelScene(const std::string& file, const ModelSceneSettings& settings) {
  auto model = mesh::readDesignModel(file, settings.scale);
  if (!model) return model.error();
  auto scene = modelScene(model->meshes, std::filesystem::path(file).stem().string(), settings);
  if (scene) {
    scene->warnings.insert(scene->warnings.begin(), model->warnings.begin(), model->warnings.end());
  }
  return scene;
}

}  // namespace traverse::sim
