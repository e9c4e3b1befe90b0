#pragma once
// Triangle meshes of building elements and prints (issue 14 items 4 and 5): an indexed
// triangle list with a name, and the checks every mesh we write passes.
//
// Units and frame are the caller's (the plan's metres, or a print's millimetres). Triangles
// are counter-clockwise seen from outside, so a closed mesh has a positive volume.
// Everything here is deterministic, single-threaded and linear in the mesh's size (welding
// and the edge check are O(n log n)).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

namespace traverse::mesh {

struct TriangleMesh {
  std::string name;  // what a viewer lists ("Wall 3")
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise from outside

  // Appends `other`'s triangles (its vertices added after ours; nothing is welded).
  void append(const TriangleMesh& other);
};

// A triangle with no face to measure against or sample (collinear or repeated vertices):
// its area, |edgeCross| / 2 with edgeCross = (b - a) x (c - a), is at most 1e-12 square
// units (or not a number).
inline bool isDegenerate(const Eigen::Vector3d& edgeCross) {
  return !(edgeCross.norm() / 2 > 1e-12);
}

// The enclosed volume by the divergence theorem: positive for a closed mesh oriented
// outward; for an open mesh a number without meaning.
double signedVolume(const TriangleMesh& m);

Eigen::AlignedBox3d bounds(const TriangleMesh& m);

// The same surface with vertices at exactly the same position merged (a mesh read from STL
// has three vertices per triangle); triangles with a repeated vertex are dropped.
TriangleMesh welded(const TriangleMesh& m);

struct EdgeReport {
  std::size_t edges = 0;        // undirected edges
  std::size_t open = 0;         // used by one triangle only
  std::size_t overused = 0;     // used by more than two triangles
  std::size_t misoriented = 0;  // used twice in the same direction (normals flipped)
  // Every edge shared by exactly two triangles, in opposite directions.
  bool closed() const { return edges > 0 && open == 0 && overused == 0 && misoriented == 0; }
};

// The edges of `m` by vertex index (weld first when the vertices are not shared).
EdgeReport checkEdges(const TriangleMesh& m);

// Triangles of `m` the segment a-b crosses (a see-through test: 0 through a hole); O(n).
std::size_t segmentCrossings(const TriangleMesh& m, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b);

}  // namespace traverse::mesh
