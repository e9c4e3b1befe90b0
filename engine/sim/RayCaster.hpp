#pragma once
// Ray casting against a SceneMesh (Embree 3 BVH over its triangles).
//
// Thread-safety: after construction every cast function may be called from any number of
// threads at once. Deterministic: the same rays give the same hits.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/Result.hpp"
#include "sim/SceneMesh.hpp"

namespace traverse::sim {

struct Ray {
  Eigen::Vector3f origin;     // [m] world
  Eigen::Vector3f direction;  // unit
  float maxRange = 100.0f;    // [m]
  float minRange = 0.0f;      // [m]
};

struct Hit {
  float distance = -1.0f;  // [m] along the ray; < 0 when nothing was hit within range
  unsigned triangle = 0;   // SceneMesh triangle index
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

  const SceneMesh& mesh() const { return mesh_; }

 private:
  struct Impl;
  explicit RayCaster(const SceneMesh& mesh);
  SceneMesh mesh_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::sim
