#include "mesh/internal/Reconstruct.hpp"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <algorithm>
#include <array>

#include "mesh/internal/Surface.hpp"

namespace traverse::mesh::internal {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

// The front's priority of a candidate facet (the facet of cell c opposite its vertex `index`):
// CGAL's default (the smallest Delaunay sphere's radius), or infinity, which keeps the facet
// out, when one of its edges is longer than the bound.
struct EdgeBound {
  double maxSquared;
  template <typename Front, typename Cell>
  double operator()(const Front& front, Cell& c, const int& index) const {
    const int v[3] = {(index + 1) % 4, (index + 2) % 4, (index + 3) % 4};  // the facet's
    for (int k = 0; k < 3; ++k) {
      const auto& a = c->vertex(v[k])->point();
      const auto& b = c->vertex(v[(k + 1) % 3])->point();
      if (CGAL::squared_distance(a, b) > maxSquared) return front.infinity();
    }
    return front.smallest_radius_delaunay_sphere(c, index);
  }
};

}  // namespace

TriangleMesh advancingFront(const std::vector<Eigen::Vector3d>& points, double maxEdge,
                            double radiusRatioBound, double beta) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(pts.begin(), pts.end(), std::back_inserter(facets),
                                               EdgeBound{maxEdge * maxEdge}, radiusRatioBound,
                                               beta);
  // The front walks the triangulation in an order that depends on memory addresses: each
  // facet rotated to start at its lowest index (its orientation kept) and the list sorted,
  // so equal clouds give equal meshes, and equal decimations.
  for (auto& f : facets) {
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  }
  std::sort(facets.begin(), facets.end());
  TriangleMesh m;
  m.vertices = points;
  for (const auto& f : facets) {
    m.triangles.emplace_back(static_cast<int>(f[0]), static_cast<int>(f[1]),
                             static_cast<int>(f[2]));
  }
  return m;
}

TriangleMesh decimated(const TriangleMesh& m, std::size_t faces) {
  if (faces == 0 || m.triangles.size() <= faces) return m;
  std::vector<Point> pts;
  for (const auto& p : m.vertices) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : m.triangles) {
    polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                        static_cast<std::size_t>(t[2])});
  }
  // Facets of a reconstruction need not agree on their orientation: made to agree (points on
  // a non-manifold edge or vertex are duplicated) before a halfedge mesh is built.
  PMP::orient_polygon_soup(pts, polygons);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) return m;
  Surface s;
  PMP::polygon_soup_to_polygon_mesh(pts, polygons, s);
  // About 3/2 edges per triangle on a surface.
  SMS::Count_stop_predicate<Surface> stop(faces * 3 / 2);
  SMS::edge_collapse(s, stop);
  s.collect_garbage();
  TriangleMesh out = fromSurface(s);
  out.name = m.name;
  return out;
}

}  // namespace traverse::mesh::internal
