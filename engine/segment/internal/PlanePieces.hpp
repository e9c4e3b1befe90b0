#pragma once
// Private to engine/segment: a plane's points on its in-plane grid, split into 8-connected
// pieces, and a piece's outline. Deterministic, single-threaded.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace traverse::segment::internal {

// An orthonormal in-plane basis: u horizontal (z x n) unless the plane is near horizontal,
// then u is x projected on the plane; v = n x u.
struct PlaneBasis {
  Eigen::Vector3d normal, u, v, origin;  // origin: a point on the plane
  explicit PlaneBasis(const Eigen::Vector3d& n, const Eigen::Vector3d& pointOnPlane);
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d r = p - origin;
    return {u.dot(r), v.dot(r)};
  }
  Eigen::Vector3d lift(const Eigen::Vector2d& q) const { return origin + u * q.x() + v * q.y(); }
};

struct Piece {
  std::vector<std::uint32_t> points;  // indices into the caller's list
  std::size_t cells = 0;              // occupied in-plane cells
};

// Splits `indices` (points of one plane) into the 8-connected pieces of their occupied
// `cell` grid on `basis`, largest first (ties: the piece holding the lower index first).
std::vector<Piece> splitPieces(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::uint32_t>& indices,
                               const PlaneBasis& basis, double cell);

// Convex hull (Andrew's monotone chain) of 2-D points, counter-clockwise, no repeated end.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

}  // namespace traverse::segment::internal
