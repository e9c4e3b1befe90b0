#pragma once
// CGAL's halfedge mesh as the two CGAL units of engine/mesh use it (Watertight.cpp,
// internal/Reconstruct.cpp), and the conversions to and from TriangleMesh. Include only from
// those units: it pulls in CGAL (build time: STYLE.md rule 8).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <vector>

#include "mesh/TriangleMesh.hpp"

namespace traverse::mesh::internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;

// `m` as a halfedge mesh; false when a triangle cannot be added (a non-manifold edge or
// vertex, or a flipped neighbour).
inline bool toSurface(const TriangleMesh& m, Surface& s) {
  std::vector<Surface::Vertex_index> v;
  v.reserve(m.vertices.size());
  for (const auto& p : m.vertices) v.push_back(s.add_vertex(Point(p.x(), p.y(), p.z())));
  bool all = true;
  for (const auto& t : m.triangles) {
    if (s.add_face(v[t[0]], v[t[1]], v[t[2]]) == Surface::null_face()) all = false;
  }
  return all;
}

// The triangles of `s` (faces of more than three vertices are left out), vertices numbered
// in `s`'s order skipping removed ones.
inline TriangleMesh fromSurface(const Surface& s) {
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

}  // namespace traverse::mesh::internal
