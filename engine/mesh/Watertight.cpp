#include "mesh/Watertight.hpp"

// The only translation unit that includes CGAL (build time: STYLE.md rule 8).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/boost/graph/helpers.h>
#include <array>

namespace traverse::mesh {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

// `m` as a halfedge mesh; false when a triangle cannot be added (a non-manifold edge or
// vertex, or a flipped neighbour).
bool toSurface(const TriangleMesh& m, Surface& s) {
  std::vector<Surface::Vertex_index> v;
  v.reserve(m.vertices.size());
  for (const auto& p : m.vertices) v.push_back(s.add_vertex(Point(p.x(), p.y(), p.z())));
  bool all = true;
  for (const auto& t : m.triangles) {
    if (s.add_face(v[t[0]], v[t[1]], v[t[2]]) == Surface::null_face()) all = false;
  }
  return all;
}

TriangleMesh fromSurface(const Surface& s) {
  TriangleMesh out;
  std::vector<int> index(s.number_of_vertices() + s.number_of_removed_vertices(), -1);
  for (const auto v : s.vertices()) {
    index[v.idx()] = static_cast<int>(out.vertices.size());
    const Point& p = s.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : s.faces()) {
    Eigen::Vector3i t;
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(s.halfedge(f), s)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    if (k == 3) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace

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
