#include "mesh/TriangleMesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace traverse::mesh {

void TriangleMesh::append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

double signedVolume(const TriangleMesh& m) {
  // Relative to the first vertex: far from the origin (a plan in world coordinates) the
  // terms stay small and the sum keeps its digits.
  if (m.vertices.empty()) return 0.0;
  const Eigen::Vector3d o = m.vertices.front();
  double six = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]] - o, b = m.vertices[t[1]] - o,
                          c = m.vertices[t[2]] - o;
    six += a.dot(b.cross(c));
  }
  return six / 6.0;
}

Eigen::AlignedBox3d bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v);
  return box;
}

TriangleMesh welded(const TriangleMesh& m) {
  TriangleMesh out;
  out.name = m.name;
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    const auto [it, added] = index.emplace(std::array<double, 3>{v.x(), v.y(), v.z()},
                                           static_cast<int>(out.vertices.size()));
    if (added) out.vertices.push_back(v);
    remap[i] = it->second;
  }
  for (const auto& t : m.triangles) {
    const Eigen::Vector3i r(remap[t[0]], remap[t[1]], remap[t[2]]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) out.triangles.push_back(r);
  }
  return out;
}

EdgeReport checkEdges(const TriangleMesh& m) {
  // Per undirected edge (low, high): how often it runs low -> high and high -> low.
  std::map<std::pair<int, int>, std::array<int, 2>> uses;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      auto& u = uses[{std::min(a, b), std::max(a, b)}];
      ++u[a < b ? 0 : 1];
    }
  }
  EdgeReport r;
  r.edges = uses.size();
  for (const auto& [edge, u] : uses) {
    const int n = u[0] + u[1];
    if (n == 1) ++r.open;
    if (n > 2) ++r.overused;
    if (n == 2 && u[0] != 1) ++r.misoriented;
  }
  return r;
}

std::size_t segmentCrossings(const TriangleMesh& m, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b) {
  // Moller-Trumbore: a hit at a fraction w in [0, 1] of the way from a to b.
  std::size_t n = 0;
  const Eigen::Vector3d d = b - a;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p0 = m.vertices[t[0]];
    const Eigen::Vector3d e1 = m.vertices[t[1]] - p0, e2 = m.vertices[t[2]] - p0;
    const Eigen::Vector3d q = d.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = a - p0, r = s.cross(e1);
    const double u = s.dot(q) / det, v = d.dot(r) / det, w = e2.dot(r) / det;
    n += u >= 0 && v >= 0 && u + v <= 1 && w >= 0 && w <= 1;
  }
  return n;
}

}  // namespace traverse::mesh
