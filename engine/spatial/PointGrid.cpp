#include "spatial/PointGrid.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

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
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (std::size_t i = 0; i < count_; ++i) {
    const Eigen::Vector3i v = voxelOf(points_[i], inverse_);
    keys[i] = packVoxel(v.x(), v.y(), v.z());
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // (key, index) pairs sort in place, by key then index: no indirection per comparison.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(count_);
  for (std::size_t i = 0; i < count_; ++i) keyed[i] = {keys[i], static_cast<std::uint32_t>(i)};
  std::vector<std::uint64_t>().swap(keys);
  std::sort(keyed.begin(), keyed.end());
  order_.resize(count_);
  for (std::size_t k = 0; k < count_; ++k) {
    order_[k] = keyed[k].second;
    const std::uint64_t key = keyed[k].first;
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
  // A bit per cell of the points' bounding box, when that is small (up to 64 bits a point,
  // 32 MB at most): most queries of a beam walk are empty air, answered here without a
  // probe of the table.
  if (count_ == 0) return;
  const Eigen::Array3d dims = (hi - lo).cast<double>().array() + 1.0;
  const double bits = dims.prod();
  if (bits > std::max(double(1 << 24), 64.0 * double(count_)) || bits > double(1u << 28)) return;
  lo_ = lo;
  dims_ = dims.cast<int>().matrix();
  occupied_.assign((static_cast<std::size_t>(bits) + 63) / 64, 0);
  for (const std::uint32_t i : order_) {
    const Eigen::Vector3i v = voxelOf(points_[i], inverse_) - lo_;
    const std::size_t bit =
        (static_cast<std::size_t>(v.x()) * dims_.y() + v.y()) * dims_.z() + v.z();
    occupied_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  }
}

std::int64_t PointGrid::findCell(int x, int y, int z) const {
  if (!occupied_.empty()) {
    const auto ux = static_cast<std::uint32_t>(x - lo_.x());
    const auto uy = static_cast<std::uint32_t>(y - lo_.y());
    const auto uz = static_cast<std::uint32_t>(z - lo_.z());
    if (ux >= static_cast<std::uint32_t>(dims_.x()) ||
        uy >= static_cast<std::uint32_t>(dims_.y()) ||
        uz >= static_cast<std::uint32_t>(dims_.z())) {
      return -1;
    }
    const std::size_t bit = (static_cast<std::size_t>(ux) * dims_.y() + uy) * dims_.z() + uz;
    if (!((occupied_[bit >> 6] >> (bit & 63)) & 1)) return -1;
  }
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
