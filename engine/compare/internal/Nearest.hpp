#pragma once
// The nearest point of a PointGrid to q, pruning the neighbour cells that cannot hold a
// nearer point than the best found so far (their box is farther): on a surface cloud most
// queries scan their own cell and one to three neighbours instead of all 26. Falls back to
// PointGrid::kNearest when nothing lies within the first shells. Same answer as
// kNearest(q, 1, maxDistance) (ties to the lower index).
#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "spatial/PointGrid.hpp"

namespace traverse::compare::internal {

// (squared distance, index) of the nearest point within maxDistance; index -1 when none.
// `coarse` (optional): the same points in larger cells, searched instead when nothing lies
// within the first shells of `grid` (a point far from the cloud).
std::pair<float, std::int64_t> nearestPoint(const spatial::PointGrid& grid,
                                            const Eigen::Vector3f& q, float maxDistance,
                                            std::vector<std::pair<float, std::uint32_t>>& scratch,
                                            const spatial::PointGrid* coarse = nullptr);

}  // namespace traverse::compare::internal
