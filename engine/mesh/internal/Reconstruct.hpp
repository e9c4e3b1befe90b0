#pragma once
// CGAL's advancing front surface reconstruction and edge-collapse decimation (the second and
// last CGAL unit of engine/mesh; see mesh/CloudMesh.hpp).
#include <Eigen/Core>
#include <vector>

#include "mesh/TriangleMesh.hpp"

namespace traverse::mesh::internal {

// Triangles with an edge longer than `maxEdge` [m] are never candidates: a planar gap wider
// than that (a doorway in a wall) is not spanned by the flat triangles the front would
// otherwise accept.
TriangleMesh advancingFront(const std::vector<Eigen::Vector3d>& points, double maxEdge,
                            double radiusRatioBound, double beta);

// `m` decimated to about `faces` triangles (Lindstrom-Turk edge collapse); `m` as it is when
// it has no more, or when its triangles do not make an oriented 2-manifold.
TriangleMesh decimated(const TriangleMesh& m, std::size_t faces);

}  // namespace traverse::mesh::internal
