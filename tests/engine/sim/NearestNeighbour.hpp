#pragma once
// Test helper: nearest-neighbour distances to a reference cloud through a voxel hash
// (cells of `cell` metres; a query looks at its own and the 26 neighbouring cells, so
// distances are exact up to `cell` and reported as `cell` beyond).
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace traverse::test {

class VoxelIndex {
 public:
  VoxelIndex(const std::vector<Eigen::Vector3f>& points, float cell);
  float nearest(const Eigen::Vector3f& q) const;  // [m], capped at `cell`

 private:
  std::int64_t key(int x, int y, int z) const;
  const std::vector<Eigen::Vector3f>& points_;
  float cell_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells_;
};

struct NnStats {
  double mean = 0.0;     // [m]
  double median = 0.0;   // [m]
  double farFraction = 0.0;  // share of queries with no neighbour within the cell size
};

NnStats nnStats(const VoxelIndex& index, const std::vector<Eigen::Vector3f>& queries, float cell);

}  // namespace traverse::test
