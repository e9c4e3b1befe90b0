#include "compare/internal/Sampling.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "spatial/VoxelKey.hpp"

namespace traverse::compare::internal {
namespace {

std::size_t occupiedCells(const std::vector<Eigen::Vector3f>& points, std::size_t stride,
                          float cell) {
  std::vector<std::uint64_t> keys;
  keys.reserve(points.size() / stride + 1);
  const float inverse = 1.0f / cell;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    keys.push_back(spatial::voxelKey(points[i], inverse));
  }
  std::sort(keys.begin(), keys.end());
  return static_cast<std::size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

}  // namespace

float gridCell(const std::vector<Eigen::Vector3f>& points, double perCell) {
  if (points.empty()) return 1.0f;
  Eigen::Vector3f lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = std::max(1e-3, static_cast<double>((hi - lo).norm()));
  const Eigen::Array3d extent = (hi - lo).cast<double>().array().max(diag * 1e-3);
  const double n = static_cast<double>(points.size());
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 200000);
  const double sample = std::ceil(n / static_cast<double>(stride));
  // The cell holding `perCell` points of the strided sample first (measured where the sample
  // is dense enough to count), then shrunk for the full cloud: surface points per cell grow
  // with the cell's square, so the full cloud's cell is sqrt(stride) times smaller. Three
  // corrections settle it (a first guess far below the spacing is corrected again).
  double cell = std::cbrt(extent.prod() / sample);
  for (int round = 0; round < 3; ++round) {
    const double occupied = static_cast<double>(occupiedCells(points, stride, float(cell)));
    cell *= std::sqrt(perCell / std::max(1.0, sample / occupied));
    cell = std::clamp(cell, 1e-3, diag);
  }
  cell /= std::sqrt(static_cast<double>(stride));
  cell = std::clamp(cell, 1e-3, diag);
  return static_cast<float>(cell);
}

std::vector<std::uint32_t> voxelSample(const std::vector<Eigen::Vector3f>& points, double voxel,
                                       std::size_t maxCount, double* used) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  for (int round = 0;; ++round) {
    const float inverse = static_cast<float>(1.0 / voxel);
    for (std::size_t i = 0; i < points.size(); ++i) {
      keyed[i] = {spatial::voxelKey(points[i], inverse), static_cast<std::uint32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::uint32_t> kept;
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (k == 0 || keyed[k].first != keyed[k - 1].first) kept.push_back(keyed[k].second);
    }
    if (maxCount == 0 || kept.size() <= maxCount || round >= 8) {
      if (used) *used = voxel;
      std::sort(kept.begin(), kept.end());
      if (maxCount != 0 && kept.size() > maxCount) kept.resize(maxCount);
      return kept;
    }
    voxel *= 1.05 * std::sqrt(static_cast<double>(kept.size()) / static_cast<double>(maxCount));
  }
}

}  // namespace traverse::compare::internal
