#include "spatial/PointGrid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "spatial/KeyIndex.hpp"
#include "spatial/RadixSort.hpp"

namespace traverse::spatial {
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

std::vector<std::uint32_t> PointGrid::moveToCellOrder(std::vector<Eigen::Vector3f>& sorted) {
  sorted.resize(count_);
  for (std::size_t j = 0; j < count_; ++j) sorted[j] = points_[order_[j]];
  std::vector<std::uint32_t> original(count_);
  original.swap(order_);
  // order_ is sorted by cell key, then index: in the copy that is 0, 1, 2, ... by construction.
  for (std::size_t j = 0; j < count_; ++j) order_[j] = static_cast<std::uint32_t>(j);
  points_ = sorted.data();
  return original;
}

void PointGrid::build() {
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (std::size_t i = 0; i < count_; ++i) {
    const Eigen::Vector3i v = voxelOf(points_[i], inverse_);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  order_.resize(count_);
  const auto addCell = [&](std::size_t k, std::uint64_t key) {
    if (cellKeys_.empty() || cellKeys_.back() != key) {
      cellKeys_.push_back(key);
      cellStart_.push_back(static_cast<std::uint32_t>(k));
    }
  };
  // The cell's place in the points' box, x-major like packVoxel, so ordering by it is ordering
  // by key. When the box has at most 2^32 cells, (place << 32 | index) words radix-sort by the
  // place in O(n), stable, so equal cells keep their points in index order.
  const Eigen::Array3d span = (hi - lo).cast<double>().array() + 1.0;
  const bool packable = lo.minCoeff() >= -(1 << 20) && hi.maxCoeff() < (1 << 20);
  if (count_ > 0 && packable && span.prod() <= 4294967296.0) {
    const std::uint64_t dy = static_cast<std::uint64_t>(span.y());
    const std::uint64_t dz = static_cast<std::uint64_t>(span.z());
    std::vector<std::uint64_t> words(count_);
    for (std::size_t i = 0; i < count_; ++i) {
      const Eigen::Vector3i v = voxelOf(points_[i], inverse_) - lo;
      const std::uint64_t place =
          (static_cast<std::uint64_t>(v.x()) * dy + static_cast<std::uint64_t>(v.y())) * dz +
          static_cast<std::uint64_t>(v.z());
      words[i] = place << 32 | i;
    }
    int bits = 1;
    while (bits < 32 && (std::uint64_t{1} << bits) < static_cast<std::uint64_t>(span.prod())) {
      ++bits;
    }
    radixSortBits(words, 32, bits);
    // A new place is a new cell: its key comes from the place (no per-point key array).
    std::uint64_t last = ~std::uint64_t{0};
    for (std::size_t k = 0; k < count_; ++k) {
      order_[k] = static_cast<std::uint32_t>(words[k] & 0xffffffffu);
      const std::uint64_t place = words[k] >> 32;
      if (place == last) continue;
      last = place;
      const auto z = static_cast<int>(place % dz), y = static_cast<int>(place / dz % dy);
      const auto x = static_cast<int>(place / dz / dy);
      addCell(k, packVoxel(lo.x() + x, lo.y() + y, lo.z() + z));
    }
  } else {
    // (key, index) pairs sort in place, by key then index: no indirection per comparison.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(count_);
    for (std::size_t i = 0; i < count_; ++i) {
      const Eigen::Vector3i v = voxelOf(points_[i], inverse_);
      keyed[i] = {packVoxel(v.x(), v.y(), v.z()), static_cast<std::uint32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t k = 0; k < count_; ++k) {
      order_[k] = keyed[k].second;
      addCell(k, keyed[k].first);
    }
  }
  cellStart_.push_back(static_cast<std::uint32_t>(count_));
  std::size_t slots = 16;
  while (slots < 2 * cellKeys_.size()) slots *= 2;
  table_.assign(slots, 0);
  mask_ = slots - 1;
  for (std::size_t c = 0; c < cellKeys_.size(); ++c) {
    std::uint64_t h = mixKey(cellKeys_[c]) & mask_;
    while (table_[h] != 0) h = (h + 1) & mask_;
    table_[h] = static_cast<std::uint32_t>(c + 1);
  }
  // A bit per cell of the points' bounding box, when that is small (up to 64 bits a point,
  // 32 MB at most): most queries of a beam walk are empty air, answered here without a
  // probe of the table.
  if (count_ == 0) return;
  boxLo_ = lo;
  boxHi_ = hi;
  const Eigen::Array3d dims = (hi - lo).cast<double>().array() + 1.0;
  const double bits = dims.prod();
  if (bits > std::max(double(1 << 24), 64.0 * double(count_)) || bits > double(1u << 28)) return;
  lo_ = lo;
  dims_ = dims.cast<int>().matrix();
  occupied_.assign((static_cast<std::size_t>(bits) + 63) / 64, 0);
  const auto occupy = [&](const Eigen::Vector3i& cell) {
    const Eigen::Vector3i v = cell - lo_;
    const std::size_t bit =
        (static_cast<std::size_t>(v.x()) * dims_.y() + v.y()) * dims_.z() + v.z();
    occupied_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  };
  if (packable) {  // keys unpack to their cells: once per cell, not per point
    for (const std::uint64_t key : cellKeys_) occupy(unpackVoxel(key));
  } else {
    for (std::size_t i = 0; i < count_; ++i) occupy(voxelOf(points_[i], inverse_));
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
  for (std::uint64_t h = mixKey(key) & mask_;; h = (h + 1) & mask_) {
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

void PointGrid::kNearest(const Eigen::Vector3f& q, std::size_t k, float maxDistance,
                         std::vector<std::pair<float, std::uint32_t>>& out) const {
  out.clear();
  if (k == 0 || count_ == 0) return;
  const float max2 = maxDistance * maxDistance;
  // `out` kept sorted, nearest first: a new entry slides in from the back (k is small).
  const auto consider = [&](std::uint32_t i) {
    const float d2 = (points_[i] - q).squaredNorm();
    if (d2 > max2) return;
    const std::pair<float, std::uint32_t> e{d2, i};
    if (out.size() == k) {
      if (!(e < out.back())) return;
      out.pop_back();
    }
    std::size_t at = out.size();
    out.push_back(e);
    while (at > 0 && e < out[at - 1]) {
      out[at] = out[at - 1];
      --at;
    }
    out[at] = e;
  };
  const auto visitCell = [&](int x, int y, int z) {
    const std::int64_t c = findCell(x, y, z);
    if (c < 0) return;
    for (const std::uint32_t* i = cellBegin(c); i != cellEnd(c); ++i) consider(*i);
  };
  const Eigen::Vector3i c0 = cellOf(q);
  // Distance from q to the nearest face of its own cell.
  const Eigen::Array3f inCell = q.array() - c0.cast<float>().array() * cell_;
  const float toFace = std::max(0.0f, std::min(inCell.minCoeff(), (cell_ - inCell).minCoeff()));
  // Shells nearer than the points' box of cells are empty; shells past it hold nothing new.
  const Eigen::Vector3i below = (boxLo_ - c0).cwiseMax(0), above = (c0 - boxHi_).cwiseMax(0);
  const int firstShell = below.cwiseMax(above).maxCoeff();
  const int lastShell = (boxHi_ - c0).cwiseAbs().cwiseMax((boxLo_ - c0).cwiseAbs()).maxCoeff();
  const auto clip = [](int from, int to, int lo, int hi) {
    return std::pair<int, int>{std::max(from, lo), std::min(to, hi)};
  };
  for (int s = firstShell; s <= lastShell; ++s) {
    if (static_cast<float>(s - 1) * cell_ + toFace > maxDistance) break;
    const double shellCells = std::pow(2.0 * s + 1.0, 3.0) - std::pow(2.0 * s - 1.0, 3.0);
    if (shellCells > static_cast<double>(cellKeys_.size())) {
      // Sparse far cells (an outlier far away): the occupied cells are fewer than a shell's,
      // so the rest are scanned once instead of shell by shell.
      for (std::size_t c = 0; c < cellKeys_.size(); ++c) {
        const Eigen::Vector3i v = unpackVoxel(cellKeys_[c]);
        if ((v - c0).cwiseAbs().maxCoeff() < s) continue;  // visited in an earlier shell
        for (const std::uint32_t* i = cellBegin(c); i != cellEnd(c); ++i) consider(*i);
      }
      break;
    }
    const auto [x0, x1] = clip(c0.x() - s, c0.x() + s, boxLo_.x(), boxHi_.x());
    const auto [y0, y1] = clip(c0.y() - s, c0.y() + s, boxLo_.y(), boxHi_.y());
    const auto [z0, z1] = clip(c0.z() - s, c0.z() + s, boxLo_.z(), boxHi_.z());
    for (int x = x0; x <= x1; ++x) {
      for (int y = y0; y <= y1; ++y) {
        const bool side = x == c0.x() - s || x == c0.x() + s || y == c0.y() - s ||
                          y == c0.y() + s;
        if (side) {
          for (int z = z0; z <= z1; ++z) visitCell(x, y, z);
        } else {  // inside the shell's x/y square only its top and bottom cells are new
          if (c0.z() - s >= z0) visitCell(x, y, c0.z() - s);
          if (s > 0 && c0.z() + s <= z1) visitCell(x, y, c0.z() + s);
        }
      }
    }
    // Every unvisited point lies at least this far from q.
    const float reach = static_cast<float>(s) * cell_ + toFace;
    if (reach >= maxDistance) break;
    if (out.size() == k && out.back().first <= reach * reach) break;
  }
}

bool PointGrid::anyWithin(const Eigen::Vector3f& q, float radius) const {
  return visitWithin(q, radius, [](std::uint32_t, float) { return true; });
}

}  // namespace traverse::spatial
