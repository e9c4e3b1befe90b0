#pragma once
// Ray casting against a SceneMesh (Embree 3 BVH over its triangles) and the scene's moving
// people (People.hpp): a ray with a firing `time` also meets the people where they are at
// that time, and the nearer of the person and the static hit wins. Rays without a time
// (the reference cloud, the truth dimensions) see the empty building only.
//
// Thread-safety: after construction (and setPeople) every cast function may be called from
// any number of threads at once. Deterministic: the same rays give the same hits.
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "core/Result.hpp"
#include "sim/People.hpp"
#include "sim/SceneMesh.hpp"

namespace traverse::sim {

struct Ray {
  Eigen::Vector3f origin;     // [m] world
  Eigen::Vector3f direction;  // unit
  float maxRange = 100.0f;    // [m]
  float minRange = 0.0f;      // [m]
  // [s] ROS time the ray is fired at: people are placed there. NaN: static scene only.
  double time = std::numeric_limits<double>::quiet_NaN();
};

struct Hit {
  float distance = -1.0f;  // [m] along the ray; < 0 when nothing was hit within range
  unsigned face = 0;       // SceneMesh face (quads) index (meaningless when person >= 0)
  int person = -1;         // index into the crowd's people when a person was hit
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit geometric normal (either side)
  bool hit() const { return distance >= 0.0f; }
};

class RayCaster {
 public:
  // An Unsupported error when Embree cannot start (e.g. a CPU without SSE2).
  static Result<std::unique_ptr<RayCaster>> create(const SceneMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Casts `rays` in batches (Embree stream API); hits[i] answers rays[i].
  std::vector<Hit> cast(const std::vector<Ray>& rays) const;
  void cast(const Ray* rays, Hit* hits, std::size_t count) const;
  Hit cast(const Ray& ray) const;

  // True when something lies between `from` and `to` (both excluded by `margin` metres).
  bool occluded(const Eigen::Vector3f& from, const Eigen::Vector3f& to, float margin) const;

  // Makes rays with a time see `crowd`'s people. Call before casting (not thread-safe).
  void setPeople(Crowd crowd) { crowd_ = std::move(crowd); }
  const Crowd& people() const { return crowd_; }

  // The surface class of a hit: Person for a person, else the triangle's class.
  SurfaceClass surfaceOf(const Hit& hit) const {
    return hit.person >= 0 ? SurfaceClass::Person : mesh_.surfaceOfFace(hit.face);
  }

  const SceneMesh& mesh() const { return mesh_; }

 private:
  struct Impl;
  explicit RayCaster(const SceneMesh& mesh);
  SceneMesh mesh_;
  Crowd crowd_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::sim
