#include "asbuilt/DesignIndex.hpp"

// The only translation unit of engine/asbuilt that includes CGAL (build time: STYLE.md rule 8).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>

namespace traverse::asbuilt {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point point(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

struct DesignIndex::Impl {
  std::vector<Triangle> triangles;
  std::vector<int> element;             // per triangle
  std::vector<Eigen::Vector3d> normal;  // per triangle, unit
  Tree tree;
};

DesignIndex::DesignIndex() : impl_(std::make_unique<Impl>()) {}
DesignIndex::~DesignIndex() = default;

Result<std::unique_ptr<DesignIndex>> DesignIndex::create(
    const std::vector<mesh::TriangleMesh>& design) {
  std::unique_ptr<DesignIndex> out(new DesignIndex());
  Impl& impl = *out->impl_;
  for (std::size_t e = 0; e < design.size(); ++e) {
    const auto& m = design[e];
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (!mesh::isDegenerate(n)) {  // degenerate triangles have no face to be off from
        impl.triangles.emplace_back(point(a), point(b), point(c));
        impl.element.push_back(static_cast<int>(e));
        impl.normal.push_back(n.normalized());
      }
    }
  }
  if (impl.triangles.empty())
    return Error::invalid("the design model holds no triangle with an area");
  impl.tree.insert(impl.triangles.begin(), impl.triangles.end());
  impl.tree.build();
  impl.tree.accelerate_distance_queries();  // built now, so queries never write
  return out;
}

NearestFace DesignIndex::nearest(const Eigen::Vector3d& p) const {
  const auto [q, it] = impl_->tree.closest_point_and_primitive(point(p));
  const auto t = static_cast<std::size_t>(it - impl_->triangles.begin());
  NearestFace f;
  f.point = {q.x(), q.y(), q.z()};
  f.element = impl_->element[t];
  f.normal = impl_->normal[t];
  const Eigen::Vector3d d = p - f.point;
  const double length = d.norm();
  f.distance = d.dot(f.normal) < 0 ? -length : length;
  return f;
}

}  // namespace traverse::asbuilt
