#include "mesh/Watertight.hpp"

// One of the two CGAL units of engine/mesh (build time: STYLE.md rule 8).
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/alpha_wrap_3.h>
#include <array>

#include "mesh/internal/Surface.hpp"

namespace traverse::mesh {
using internal::fromSurface;
using internal::Point;
using internal::Surface;
using internal::toSurface;
namespace PMP = CGAL::Polygon_mesh_processing;

SolidCheck checkSolid(const TriangleMesh& m) {
  SolidCheck c;
  Surface s;
  c.manifold = toSurface(m, s);
  c.closed = !s.is_empty() && CGAL::is_closed(s);
  c.selfIntersects = PMP::does_self_intersect(s);
  c.boundsVolume = c.closed && !c.selfIntersects && PMP::does_bound_a_volume(s);
  return c;
}

Result<TriangleMesh> alphaWrap(const TriangleMesh& soup, const WrapSettings& settings) {
  if (!(settings.alpha > 0) || !(settings.offset > 0)) {
    return Error::invalid("the wrap's alpha and offset must be above 0");
  }
  if (soup.triangles.empty()) return Error::invalid("there is nothing to wrap");
  std::vector<Point> points;
  points.reserve(soup.vertices.size());
  for (const auto& p : soup.vertices) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles) {
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                     static_cast<std::size_t>(t[2])});
  }
  Surface wrap;
  CGAL::alpha_wrap_3(points, faces, settings.alpha, settings.offset, wrap);
  TriangleMesh out = fromSurface(wrap);
  out.name = soup.name;
  return out;
}

}  // namespace traverse::mesh
