#pragma once
// Private helpers of engine/compare: a neighbour-grid cell from a cloud's density, and a
// deterministic voxel subsample.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace traverse::compare::internal {

// A PointGrid cell [m] holding about `perCell` points of a surface-like cloud (points on
// walls and floors: the count per cell grows with the cell's area). Measured on a strided
// sample of at most 200 k points; deterministic.
float gridCell(const std::vector<Eigen::Vector3f>& points, double perCell = 8.0);

// Indices (ascending) of the lowest-index point of each occupied voxel of `voxel` metres,
// with the voxel grown until at most `maxCount` remain (0: no limit). Deterministic.
// `used` (when given) receives the voxel finally used [m].
std::vector<std::uint32_t> voxelSample(const std::vector<Eigen::Vector3f>& points, double voxel,
                                       std::size_t maxCount, double* used = nullptr);

}  // namespace traverse::compare::internal
