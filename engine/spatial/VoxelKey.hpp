#pragma once
// The one voxel key of the engine: integer cell coordinates packed into 64 bits, 21 bits per
// axis (cells -2^20 .. 2^20 - 1 from the origin: +-10 km at 1 cm). Used by every grid, map and
// thinning so that two modules never disagree about which cell a point is in.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace traverse::spatial {

inline std::uint64_t packVoxel(int x, int y, int z) {
  const auto u = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffff; };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

inline Eigen::Vector3i unpackVoxel(std::uint64_t key) {
  const auto v = [](std::uint64_t bits) { return static_cast<int>(bits & 0x1fffff) - (1 << 20); };
  return {v(key >> 42), v(key >> 21), v(key)};
}

// The integer cell of p for cells of `inverseSize` = 1 / size [1/m].
inline Eigen::Vector3i voxelOf(const Eigen::Vector3f& p, float inverseSize) {
  return {static_cast<int>(std::floor(p.x() * inverseSize)),
          static_cast<int>(std::floor(p.y() * inverseSize)),
          static_cast<int>(std::floor(p.z() * inverseSize))};
}

inline std::uint64_t voxelKey(const Eigen::Vector3f& p, float inverseSize) {
  const Eigen::Vector3i c = voxelOf(p, inverseSize);
  return packVoxel(c.x(), c.y(), c.z());
}

}  // namespace traverse::spatial
