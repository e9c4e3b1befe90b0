#include "spatial/PointGrid.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace traverse::spatial {
namespace {

std::uint64_t mix(std::uint64_t k) {  // splitmix64's finaliser: spreads neighbouring keys
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ull;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebull;
  return k ^ (k >> 31);
}

}  // namespace

PointGrid::PointGrid(const std::vector<Eigen::Vector3f>& points, float cell)
    : PointGrid(points.data(), points.size(), cell) {}

PointGrid::PointGrid(const Eigen::Vector3f* points, std::size_t count, float cell)
    : points_(points), count_(count), cell_(cell), inverse_(1.0f / cell) {
  if (!(cell > 0.0f)) throw std::invalid_argument("PointGrid: the cell size must be > 0");
  if (count > std::numeric_limits<std::uint32_t>::max() - 1) {
    throw std::invalid_argument("PointGrid: more than 4 G points");
  }
  build();
}

void PointGrid::build() {
  std::vector<std::uint64_t> keys(count_);
  for (std::size_t i = 0; i < count_; ++i) keys[i] = voxelKey(points_[i], inverse_);
  order_.resize(count_);
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  for (std::size_t k = 0; k < count_; ++k) {
    const std::uint64_t key = keys[order_[k]];
    if (cellKeys_.empty() || cellKeys_.back() != key) {
      cellKeys_.push_back(key);
      cellStart_.push_back(static_cast<std::uint32_t>(k));
    }
  }
  cellStart_.push_back(static_cast<std::uint32_t>(count_));
  std::size_t slots = 16;
  while (slots < 2 * cellKeys_.size()) slots *= 2;
  table_.assign(slots, 0);
  mask_ = slots - 1;
  for (std::size_t c = 0; c < cellKeys_.size(); ++c) {
    std::uint64_t h = mix(cellKeys_[c]) & mask_;
    while (table_[h] != 0) h = (h + 1) & mask_;
    table_[h] = static_cast<std::uint32_t>(c + 1);
  }
}

std::int64_t PointGrid::findCell(int x, int y, int z) const {
  const std::uint64_t key = packVoxel(x, y, z);
  for (std::uint64_t h = mix(key) & mask_;; h = (h + 1) & mask_) {
    const std::uint32_t e = table_[h];
    if (e == 0) return -1;
    if (cellKeys_[e - 1] == key) return static_cast<std::int64_t>(e - 1);
  }
}

std::int64_t PointGrid::nearest(const Eigen::Vector3f& q, float maxDistance) const {
  std::int64_t best = -1;
  float bestD2 = maxDistance * maxDistance;
  forEachWithin(q, maxDistance, [&](std::uint32_t i, float d2) {
    const bool closer = best < 0 ? d2 <= bestD2 : d2 < bestD2 || (d2 == bestD2 && i < best);
    if (closer) {
      bestD2 = d2;
      best = i;
    }
  });
  return best;
}

bool PointGrid::anyWithin(const Eigen::Vector3f& q, float radius) const {
  return visitWithin(q, radius, [](std::uint32_t, float) { return true; });
}

}  // namespace traverse::spatial
