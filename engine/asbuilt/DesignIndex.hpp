#pragma once
// The nearest design triangle of any point: an AABB tree (CGAL's AABB_tree, kept inside
// DesignIndex.cpp) over every triangle of the design model's elements.
//
// The signed distance is measured against the nearest triangle's outward normal (its
// vertices counter-clockwise seen from outside, as mesh::TriangleMesh promises): positive in
// front of the design face (outside the element's solid), negative behind it. A foreign
// model with flipped triangles flips the sign of the points nearest to them.
//
// Frame: the model's metres. Cost: building O(n log n) for n triangles; a query O(log n).
// Thread-safety: after create() every query may run on any number of threads at once.
// Deterministic for a given tree (the same design, so the same tree): a point equally near
// two triangles gets the one CGAL's traversal keeps, the same on every run and thread; which
// one (not necessarily the lower index) is CGAL's choice.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"

namespace traverse::asbuilt {

struct NearestFace {
  double distance = 0.0;  // [m] signed: + in front of the face, - behind it
  int element = -1;       // index of the element (mesh) the triangle belongs to
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit outward normal of that triangle
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // [m] the nearest point on it
};

class DesignIndex {
 public:
  // Invalid when no element holds a triangle with an area.
  static Result<std::unique_ptr<DesignIndex>> create(const std::vector<mesh::TriangleMesh>& design);
  ~DesignIndex();
  DesignIndex(const DesignIndex&) = delete;
  DesignIndex& operator=(const DesignIndex&) = delete;

  NearestFace nearest(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  DesignIndex();
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::asbuilt
