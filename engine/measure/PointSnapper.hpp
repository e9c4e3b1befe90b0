#pragma once
// Snapping a pick to the nearest point of a cloud: a voxel hash (cell = `cell` metres) over
// the cloud's world positions, searched in growing shells of cells until the nearest point
// is certain or `maxDistance` is exceeded.
//
// Holds a reference to nothing: positions are copied (world, double). Build O(n); a query
// visits the cells within its radius. Queries are const and thread-safe.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/PointCloud.hpp"

namespace traverse::measure {

struct SnapResult {
  std::size_t index = 0;                             // in the cloud
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] world
  double distance = 0.0;                             // [m] from the query
};

class PointSnapper {
 public:
  explicit PointSnapper(const PointCloud& cloud, double cell = 0.05);
  // The nearest point within maxDistance [m] of `query` (world), or none.
  std::optional<SnapResult> nearest(const Eigen::Vector3d& query, double maxDistance) const;
  std::size_t size() const { return positions_.size(); }

 private:
  std::int64_t keyOf(std::int64_t ix, std::int64_t iy, std::int64_t iz) const;
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const;
  double cell_;
  std::vector<Eigen::Vector3d> positions_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace traverse::measure
