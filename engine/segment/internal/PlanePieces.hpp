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

// The key of the in-plane cell of `cell` metres holding q (the one splitPieces bins by).
std::uint64_t planeCellKey(const Eigen::Vector2d& q, double cell);

struct Piece {
  std::vector<std::uint32_t> points;     // indices into the caller's list
  std::size_t cells = 0;                 // occupied in-plane cells
  std::vector<Eigen::Vector2d> outline;  // [m] on the basis: see cellOutline
};

// Splits `indices` (points of one plane) into the 8-connected pieces of their occupied
// `cell` grid on `basis`, largest first (ties: the piece holding the lower index first),
// each with its outline.
std::vector<Piece> splitPieces(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::uint32_t>& indices, const PlaneBasis& basis,
                               double cell);

// The outer boundary of a set of occupied grid cells (integer coordinates, cells of `cell`
// metres): the longest counter-clockwise loop of cell edges with an empty cell on their
// outside, corners only (collinear vertices dropped), no repeated end. Holes are not
// outlined. Concave: an L-shaped room gives six corners.
std::vector<Eigen::Vector2d> cellOutline(const std::vector<Eigen::Vector2i>& cells, double cell);

}  // namespace traverse::segment::internal
