#include "filters/CloudFilters.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <unordered_map>

#include "core/Parallel.hpp"
#include "spatial/KeyIndex.hpp"
#include "spatial/PointGrid.hpp"
#include "spatial/RadixSort.hpp"
#include "spatial/VoxelKey.hpp"

namespace traverse::filters {
namespace {

using Index = std::uint32_t;

// Runs fn(begin, end) over [0, n) in blocks on both cores; fn writes per index only.
template <class Fn>
void forBlocks(std::size_t n, Fn&& fn, std::size_t block = 1 << 14) {
  const std::size_t blocks = (n + block - 1) / block;
  parallelFor(blocks, [&](std::size_t b) { fn(b * block, std::min(n, (b + 1) * block)); });
}

// The points copied in a grid's cell order, with a grid over the copy: a cell's points sit
// side by side in memory, so neighbour queries read memory in runs instead of a cache line per
// candidate. original[j] is the input index of points[j].
struct CellSorted {
  std::vector<Eigen::Vector3f> points;
  std::vector<Index> original;
  std::unique_ptr<spatial::PointGrid> grid;

  CellSorted(const std::vector<Eigen::Vector3f>& p, float cell)
      : grid(std::make_unique<spatial::PointGrid>(p, cell)) {
    original = grid->moveToCellOrder(points);
  }
};

// The `quantile` of the points' k-th neighbour distances (the median by default), from a
// sample of k-nearest queries on a first grid: a cell size for k-nearest searches.
float knnCell(const std::vector<Eigen::Vector3f>& p, std::size_t k, double quantile) {
  Eigen::Vector3f lo = p.front(), hi = p.front();
  for (const auto& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3f e = (hi - lo).cwiseMax(1e-3f);
  // As if the points covered the box's faces evenly: an area per point, times k.
  const double area = 2.0 * (double(e.x()) * e.y() + double(e.y()) * e.z() + double(e.z()) * e.x());
  const float guess = static_cast<float>(std::sqrt(area / double(p.size()) * double(k)));
  const spatial::PointGrid probe(p, std::max(guess, 1e-3f));
  std::vector<float> kth;
  std::vector<std::pair<float, Index>> nn;
  const std::size_t step = std::max<std::size_t>(1, p.size() / 1000);
  for (std::size_t i = 0; i < p.size(); i += step) {
    probe.kNearest(p[i], k + 1, std::numeric_limits<float>::max(), nn);
    if (nn.size() == k + 1) kth.push_back(std::sqrt(nn.back().first));
  }
  if (kth.empty()) return std::max(guess, 1e-3f);
  const auto at = std::min(kth.size() - 1, static_cast<std::size_t>(quantile * double(kth.size())));
  std::nth_element(kth.begin(), kth.begin() + static_cast<long>(at), kth.end());
  return std::max(kth[at], 1e-4f);
}

// How far a cell's bounds as computed (corner = index * size, in float) may lie from where
// voxelOf's rounding puts them, near q: a few float steps of q's coordinates and the size.
float roundingSlack(const Eigen::Vector3f& q, float size) {
  return (q.cwiseAbs().maxCoeff() + size) * 1e-6f + size * 1e-4f;
}

// The k smallest distances from q to the points of a cell-ordered grid other than `self`,
// for the few queries whose k nearest lie beyond the 27 cells around them (stray points in
// the air, sparse edges): the cells gathered in blocks of 8 x 8 x 8, shells of blocks visited
// outwards, and a block or cell skipped when its box lies beyond the k-th distance found so
// far. Empty air then costs one lookup per block, not one per cell.
class FarNeighbours {
 public:
  static constexpr int kBlock = 8;

  FarNeighbours(const spatial::PointGrid& grid, const std::vector<Eigen::Vector3f>& p)
      : grid_(grid), p_(p), size_(grid.cell() * kBlock) {
    std::vector<std::uint32_t> blockOf(grid.cellCount());
    std::vector<std::uint32_t> count;
    for (std::size_t c = 0; c < grid.cellCount(); ++c) {
      const Eigen::Vector3i b = blockOfCell(spatial::unpackVoxel(grid.cellKey(c)));
      lo_ = c == 0 ? b : lo_.cwiseMin(b);
      hi_ = c == 0 ? b : hi_.cwiseMax(b);
      const auto [id, added] = blocks_.insert(spatial::packVoxel(b.x(), b.y(), b.z()));
      if (added) count.push_back(0);
      ++count[id];
      blockOf[c] = id;
    }
    start_.assign(count.size() + 1, 0);
    for (std::size_t b = 0; b < count.size(); ++b) start_[b + 1] = start_[b] + count[b];
    cells_.resize(grid.cellCount());
    std::vector<std::uint32_t> at(start_.begin(), start_.end() - 1);
    for (std::size_t c = 0; c < grid.cellCount(); ++c) {
      cells_[at[blockOf[c]]++] = static_cast<std::uint32_t>(c);
    }
  }

  // top: the k smallest squared distances, ascending (fewer when the cloud has fewer others).
  // On entry top holds those of the points in the 27 cells around q's cell `own` (ascending,
  // at most k): those cells are not visited again, and top's k-th bounds the search at once.
  void kSmallest(const Eigen::Vector3f& q, const Eigen::Vector3i& own, std::uint32_t self,
                 std::size_t k, std::vector<float>& top) const {
    const auto bound = [&] {
      return top.size() < k ? std::numeric_limits<float>::infinity() : top.back();
    };
    // Squared distance from q to a box grown by the rounding of cell bounds, so that nothing
    // near is skipped.
    const float slack = roundingSlack(q, size_);
    const auto boxDistance2 = [&](const Eigen::Array3f& lo, float side) {
      const Eigen::Array3f d =
          (lo - slack - q.array()).max(q.array() - (lo + side + slack)).max(0.0f);
      return d.matrix().squaredNorm();
    };
    const auto visitBlock = [&](const Eigen::Vector3i& b) {
      const std::uint32_t id = blocks_.find(spatial::packVoxel(b.x(), b.y(), b.z()));
      if (id == spatial::KeyIndex::kNone) return;
      if (boxDistance2(b.cast<float>().array() * size_, size_) > bound()) return;
      const float h = grid_.cell();
      for (std::uint32_t e = start_[id]; e < start_[id + 1]; ++e) {
        const std::uint32_t c = cells_[e];
        const Eigen::Vector3i v = spatial::unpackVoxel(grid_.cellKey(c));
        if ((v - own).cwiseAbs().maxCoeff() <= 1) continue;  // in top already
        if (boxDistance2(v.cast<float>().array() * h, h) > bound()) continue;
        for (const std::uint32_t* i = grid_.cellBegin(c); i != grid_.cellEnd(c); ++i) {
          if (*i == self) continue;
          const float d2 = (p_[*i] - q).squaredNorm();
          if (top.size() == k) {
            if (!(d2 < top.back())) continue;
            top.pop_back();
          }
          top.insert(std::upper_bound(top.begin(), top.end(), d2), d2);
        }
      }
    };
    const Eigen::Vector3i b0 = blockOfCell(grid_.cellOf(q));
    const Eigen::Array3f inBlock = q.array() - b0.cast<float>().array() * size_;
    const float toFace = std::max(0.0f, std::min(inBlock.minCoeff(), (size_ - inBlock).minCoeff()));
    const int lastShell = (hi_ - b0).cwiseAbs().cwiseMax((lo_ - b0).cwiseAbs()).maxCoeff();
    for (int s = 0; s <= lastShell; ++s) {
      const double shellBlocks = std::pow(2.0 * s + 1.0, 3.0) - std::pow(2.0 * s - 1.0, 3.0);
      if (shellBlocks > static_cast<double>(blocks_.size())) {  // fewer blocks left than a shell
        for (const std::uint64_t key : blocks_.keys()) {
          const Eigen::Vector3i b = spatial::unpackVoxel(key);
          if ((b - b0).cwiseAbs().maxCoeff() >= s) visitBlock(b);
        }
        return;
      }
      for (int x = -s; x <= s; ++x) {
        for (int y = -s; y <= s; ++y) {
          const bool side = std::abs(x) == s || std::abs(y) == s;
          for (int z = -s; z <= s; z += side || s == 0 ? 1 : 2 * s) {
            visitBlock(b0 + Eigen::Vector3i(x, y, z));
          }
        }
      }
      // Every unvisited point lies at least this far from q.
      const float reach = std::max(0.0f, static_cast<float>(s) * size_ + toFace - slack);
      if (top.size() == k && top.back() <= reach * reach) return;
    }
  }

 private:
  static Eigen::Vector3i blockOfCell(const Eigen::Vector3i& v) {
    const auto down = [](int a) { return a >= 0 ? a / kBlock : -((-a + kBlock - 1) / kBlock); };
    return {down(v.x()), down(v.y()), down(v.z())};
  }
  const spatial::PointGrid& grid_;
  const std::vector<Eigen::Vector3f>& p_;
  float size_;
  spatial::KeyIndex blocks_;
  std::vector<std::uint32_t> start_, cells_;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), hi_ = Eigen::Vector3i::Zero();
};

// Points as three coordinate arrays, padded with far-away points to a multiple of 4, so that
// squared distances to a point go four at a time.
struct Coordinates {
  std::vector<float> x, y, z;
  std::size_t size = 0;  // without the padding
  void clear() {
    x.clear();
    y.clear();
    z.clear();
    size = 0;
  }
  void append(const Eigen::Vector3f* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      x.push_back(p[i].x());
      y.push_back(p[i].y());
      z.push_back(p[i].z());
    }
    size += n;
  }
  void pad() {
    constexpr float kFar = 1e30f;  // its squared distance is infinite
    while (x.size() % 4) {
      x.push_back(kFar);
      y.push_back(kFar);
      z.push_back(kFar);
    }
  }
  // out[i] = squared distance of point i from q, rounded exactly as Eigen's
  // (p - q).squaredNorm(): dx^2 + (dy^2 + dz^2). out holds x.size() floats.
  void squaredDistances(const Eigen::Vector3f& q, float* out) const {
    using V4 = float __attribute__((vector_size(16)));
    const V4 qx = {q.x(), q.x(), q.x(), q.x()}, qy = {q.y(), q.y(), q.y(), q.y()},
             qz = {q.z(), q.z(), q.z(), q.z()};
    for (std::size_t i = 0; i < x.size(); i += 4) {
      V4 a, b, c;
      std::memcpy(&a, x.data() + i, sizeof a);
      std::memcpy(&b, y.data() + i, sizeof b);
      std::memcpy(&c, z.data() + i, sizeof c);
      a -= qx;
      b -= qy;
      c -= qz;
      const V4 d = a * a + (b * b + c * c);
      std::memcpy(out + i, &d, sizeof d);
    }
  }
};

// The k smallest of v[0, n) to out[0, k), ascending (k <= n; out holds k + 1: the rest land
// in out[k]). Each value's place is the count of values before it (smaller, or equal and
// earlier), four at a time: no branch on the data, which a sort of a few dozen values
// mispredicts at nearly every step. v must hold +inf (or be readable) up to n rounded up to 4.
void smallestByRank(const float* v, std::size_t n, std::size_t k, float* out) {
  using V4 = float __attribute__((vector_size(16)));
  using I4 = std::int32_t __attribute__((vector_size(16)));
  const std::size_t n4 = (n + 3) & ~std::size_t{3};
  for (std::size_t i = 0; i < n; ++i) {
    const float x = v[i];
    const V4 xv = {x, x, x, x};
    const auto ii = static_cast<std::int32_t>(i);
    const I4 iv = {ii, ii, ii, ii};
    I4 jv = {0, 1, 2, 3};
    I4 before = {0, 0, 0, 0};  // -1 per lane and value before x
    for (std::size_t j = 0; j < n4; j += 4) {
      V4 a;
      std::memcpy(&a, v + j, sizeof a);
      before += (a < xv) | ((a == xv) & (jv < iv));
      jv += 4;
    }
    const auto rank = static_cast<std::size_t>(-(before[0] + before[1] + before[2] + before[3]));
    out[std::min(rank, k)] = x;
  }
}

// Moves the k smallest of v[0, n) to v[0, k), ascending (k <= n): insertion into a sorted
// front, each later value first compared with the largest kept (few get in: k is small).
void smallestFirst(float* v, std::size_t n, std::size_t k) {
  for (std::size_t i = 1; i < k; ++i) {
    const float x = v[i];
    std::size_t at = i;
    for (; at > 0 && x < v[at - 1]; --at) v[at] = v[at - 1];
    v[at] = x;
  }
  for (std::size_t i = k; i < n; ++i) {
    const float x = v[i];
    if (!(x < v[k - 1])) continue;
    std::size_t at = k - 1;
    for (; at > 0 && x < v[at - 1]; --at) v[at] = v[at - 1];
    v[at] = x;
  }
}

}  // namespace

std::string FilterStep::describe() const {
  std::ostringstream os;
  const auto v = [&](std::size_t i) { return i < values.size() ? values[i] : 0.0; };
  switch (kind) {
    case Kind::kRange: os << "range " << v(0) << "-" << v(1) << " m"; break;
    case Kind::kBox:
      os << "box (" << v(0) << ", " << v(1) << ", " << v(2) << ")-(" << v(3) << ", " << v(4)
         << ", " << v(5) << ")";
      break;
    case Kind::kVoxel:
      os << "voxel " << v(0) << " m ("
         << (voxelPoint == VoxelPoint::kCentroid ? "centroid" : "nearest real point") << ")";
      break;
    case Kind::kStatistical: os << "statistical outliers k " << v(0) << ", sigma " << v(1); break;
    case Kind::kRadius: os << "radius outliers " << v(0) << " m, " << v(1) << " neighbours"; break;
    case Kind::kMls: os << "mls " << v(0) << " m (" << (quadric ? "quadric" : "plane") << ")"; break;
    case Kind::kSpacing: os << "spacing " << v(0) << " m"; break;
    case Kind::kRandom:
      if (v(0) < 1.0) {
        os << "random " << v(0) * 100.0 << " %";
      } else {
        os << "random " << static_cast<std::uint64_t>(v(0)) << " points";
      }
      break;
  }
  return os.str();
}

Status FilterStep::validate() const {
  const auto need = [&](std::size_t n, const char* what) -> Status {
    if (values.size() != n) return Error::invalid(std::string(what));
    for (double x : values) {
      if (!std::isfinite(x)) return Error::invalid(std::string(what));
    }
    return {};
  };
  switch (kind) {
    case Kind::kRange:
      if (auto st = need(2, "the range filter takes MIN,MAX in metres"); !st) return st;
      if (values[0] < 0 || values[1] <= values[0])
        return Error::invalid("the range filter needs 0 <= MIN < MAX");
      return {};
    case Kind::kBox:
      if (auto st = need(6, "the box filter takes X0,Y0,Z0,X1,Y1,Z1 in metres"); !st) return st;
      if (values[3] < values[0] || values[4] < values[1] || values[5] < values[2])
        return Error::invalid("the box's second corner must not be below its first on any axis");
      return {};
    case Kind::kVoxel:
      if (auto st = need(1, "the voxel filter takes a cell size in metres"); !st) return st;
      if (values[0] <= 0) return Error::invalid("the voxel size must be greater than 0");
      return {};
    case Kind::kStatistical:
      if (auto st = need(2, "the statistical outlier filter takes K,SIGMA"); !st) return st;
      if (values[0] < 1 || values[0] > 1000 || values[0] != std::floor(values[0]))
        return Error::invalid("the statistical outlier filter's K must be a whole number 1-1000");
      if (values[1] < 0) return Error::invalid("the statistical outlier filter's SIGMA must be >= 0");
      return {};
    case Kind::kRadius:
      if (auto st = need(2, "the radius outlier filter takes RADIUS,MIN"); !st) return st;
      if (values[0] <= 0) return Error::invalid("the radius outlier filter's RADIUS must be > 0");
      if (values[1] < 1 || values[1] != std::floor(values[1]) || values[1] > 100000)
        return Error::invalid("the radius outlier filter's MIN must be a whole number >= 1");
      return {};
    case Kind::kMls:
      if (auto st = need(1, "the MLS filter takes a radius in metres"); !st) return st;
      if (values[0] <= 0) return Error::invalid("the MLS radius must be greater than 0");
      return {};
    case Kind::kSpacing:
      if (auto st = need(1, "the spacing filter takes a distance in metres"); !st) return st;
      if (values[0] <= 0) return Error::invalid("the minimum spacing must be greater than 0");
      return {};
    case Kind::kRandom:
      if (auto st = need(1, "the random filter takes a count or a fraction"); !st) return st;
      if (values[0] <= 0 || (values[0] >= 1 && values[0] != std::floor(values[0])))
        return Error::invalid("the random filter keeps a whole count >= 1 or a fraction in (0, 1)");
      return {};
  }
  return {};
}

PointCloud rangeFilter(const PointCloud& cloud, double minRange, double maxRange,
                       const SensorOrigins& sensors) {
  const double lo2 = minRange * minRange, hi2 = maxRange * maxRange;
  // Sensor positions in the cloud's frame, by pose id (dense: ids are small).
  std::vector<Eigen::Vector3d> at;
  if (!sensors.byPose.empty()) {
    at.assign(sensors.byPose.rbegin()->first + 1, Eigen::Vector3d::Zero());
    for (const auto& [id, w] : sensors.byPose) at[id] = w - cloud.origin;
  }
  const Eigen::Vector3d worldOrigin = -cloud.origin;
  std::vector<std::uint8_t> keep(cloud.size());
  forBlocks(cloud.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Eigen::Vector3d s = at.empty() ? worldOrigin : at[cloud.poseId[i]];
      const double d2 = (cloud.positions[i].cast<double>() - s).squaredNorm();
      keep[i] = d2 >= lo2 && d2 <= hi2;
    }
  });
  std::vector<Index> idx;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) idx.push_back(static_cast<Index>(i));
  }
  return selectPoints(cloud, idx);
}

PointCloud boxFilter(const PointCloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Index> idx;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d w = cloud.world(i);
    if ((w.array() >= lo.array()).all() && (w.array() <= hi.array()).all()) {
      idx.push_back(static_cast<Index>(i));
    }
  }
  return selectPoints(cloud, idx);
}

PointCloud voxelFilter(const PointCloud& cloud, double size, VoxelPoint point,
                       const Eigen::Vector3d& gridOrigin) {
  const std::size_t n = cloud.size();
  if (n == 0) return cloud;
  // A point's cell, counted from the grid origin in double (floor(world - origin) / size) so
  // that a cloud far from its origin and the same cloud re-based give the same cells.
  const Eigen::Vector3d shift = cloud.origin - gridOrigin;
  const auto cellOf = [&](const Eigen::Vector3f& p) -> Eigen::Array3d {
    return ((p.cast<double>() + shift) / size).array().floor();
  };
  const auto axisCell = [&](float x, int axis) {
    return std::floor((double(x) + shift[axis]) / size);
  };
  // The box of cells from the box of the points: a point's cell along an axis never decreases
  // with its coordinate (sums and quotients round monotonically), so the lowest and highest
  // cells are those of the lowest and highest coordinates.
  constexpr std::size_t kHalves = 2;
  const std::size_t half = (n + 1) / 2;
  std::array<Eigen::Vector3f, kHalves> lo, hi;
  parallelFor(kHalves, [&](std::size_t t) {
    lo[t] = hi[t] = cloud.positions[std::min(n - 1, t * half)];
    for (std::size_t i = t * half; i < std::min(n, (t + 1) * half); ++i) {
      lo[t] = lo[t].cwiseMin(cloud.positions[i]);
      hi[t] = hi[t].cwiseMax(cloud.positions[i]);
    }
  });
  const Eigen::Array3d lowest = cellOf(lo[0].cwiseMin(lo[1]));
  const Eigen::Array3d span = cellOf(hi[0].cwiseMax(hi[1])) - lowest + 1.0;
  // Cells are numbered with the longest axis major; slabs across that axis split the points
  // so that each slab's cells are found and summed in cache, both cores taking slabs. The
  // output comes in cell-number order, each cell's points in index order (ties of the
  // nearest real point go to the lower index).
  int major = 0;
  span.maxCoeff(&major);
  const int mid = (major + 1) % 3, minor = (major + 2) % 3;
  const auto slabsOf = static_cast<std::size_t>(std::min(span[major], 1024.0));
  const double perSlab = span[major] / double(slabsOf);
  struct Record {
    Eigen::Vector3f p;
    Index index;
  };
  // Counting sort of the points into slabs: each half counts (noting each point's slab),
  // then writes its part. Each half its own counters: halves sharing a cache line of
  // counters would take it from each other on every point.
  std::array<std::vector<std::size_t>, kHalves> count, cursor;
  std::vector<std::uint16_t> slabOfPoint(n);  // slabsOf <= 1024
  parallelFor(kHalves, [&](std::size_t t) {
    count[t].assign(slabsOf, 0);
    for (std::size_t i = t * half; i < std::min(n, (t + 1) * half); ++i) {
      const double c = axisCell(cloud.positions[i][major], major) - lowest[major];
      const auto sl = std::min(slabsOf - 1, static_cast<std::size_t>(c / perSlab));
      slabOfPoint[i] = static_cast<std::uint16_t>(sl);
      ++count[t][sl];
    }
  });
  std::vector<std::size_t> slabStart(slabsOf + 1, 0);
  for (auto& c : cursor) c.resize(slabsOf);
  std::size_t at = 0;
  for (std::size_t sl = 0; sl < slabsOf; ++sl) {
    slabStart[sl] = at;
    for (std::size_t t = 0; t < kHalves; ++t) {
      cursor[t][sl] = at;
      at += count[t][sl];
    }
  }
  slabStart[slabsOf] = n;
  // Default-initialised (not zeroed): every record is written below.
  std::unique_ptr<Record[]> records(new Record[n]);
  parallelFor(kHalves, [&](std::size_t t) {
    for (std::size_t i = t * half; i < std::min(n, (t + 1) * half); ++i) {
      const Eigen::Vector3f& p = cloud.positions[i];
      records[cursor[t][slabOfPoint[i]]++] = {p, static_cast<Index>(i)};
    }
  });
  std::vector<std::uint16_t>().swap(slabOfPoint);
  // Per slab: each record's cell number within the slab, then per cell (in number order) the
  // centroid of its records and the real point nearest it, its records taken in index order
  // (the sums so in the same order whichever way the cells are found).
  std::vector<std::vector<Eigen::Vector3f>> centroids(slabsOf);
  std::vector<std::vector<Index>> nearests(slabsOf);
  // A slab's cells in a dense array when it has few (a few MB per core at most): the records
  // summed into their cells in one pass, no sort. Else the records radix-sorted by cell.
  struct Dense {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint32_t count = 0, slot = 0;  // slot: the cell's place among the slab's used cells
  };
  struct Work {
    std::vector<Dense> dense;
    std::vector<std::uint64_t> number, used;
    std::vector<float> best;
  };
  const auto denseSlab = [&](std::size_t sl, const Record* rec, std::size_t m, Work& w) {
    std::vector<Dense>& dense = w.dense;
    w.used.clear();
    for (std::size_t k = 0; k < m; ++k) {
      Dense& d = dense[w.number[k]];
      if (d.count++ == 0) w.used.push_back(w.number[k]);
      d.sum += rec[k].p.cast<double>();
    }
    std::sort(w.used.begin(), w.used.end());
    auto& centroid = centroids[sl];
    auto& nearest = nearests[sl];
    centroid.resize(w.used.size());
    nearest.assign(w.used.size(), 0);
    w.best.assign(w.used.size(), std::numeric_limits<float>::max());
    for (std::size_t u = 0; u < w.used.size(); ++u) {
      Dense& d = dense[w.used[u]];
      d.slot = static_cast<std::uint32_t>(u);
      centroid[u] = (d.sum / double(d.count)).cast<float>();
    }
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t u = dense[w.number[k]].slot;
      const float d2 = (rec[k].p - centroid[u]).squaredNorm();
      if (d2 < w.best[u]) {
        w.best[u] = d2;
        nearest[u] = rec[k].index;
      }
    }
    for (const std::uint64_t c : w.used) dense[c] = Dense{};
  };
  const auto sortedSlab = [&](std::size_t sl, const Record* rec, std::size_t m, double cellsHere,
                              const std::vector<std::uint64_t>& number) {
    std::vector<std::uint32_t> sorted(m);
    if (cellsHere < 4294967295.0) {
      std::vector<std::uint64_t> words(m);
      for (std::size_t k = 0; k < words.size(); ++k) words[k] = number[k] << 32 | k;
      const int bits = std::max(1, static_cast<int>(std::ceil(std::log2(cellsHere + 1.0))));
      spatial::radixSortBits(words, 32, bits);
      for (std::size_t k = 0; k < words.size(); ++k) sorted[k] = words[k] & 0xffffffffu;
    } else {  // a huge sparse box: numbers beyond 32 bits
      for (std::size_t k = 0; k < sorted.size(); ++k) sorted[k] = static_cast<std::uint32_t>(k);
      std::stable_sort(sorted.begin(), sorted.end(),
                       [&](std::uint32_t x, std::uint32_t y) { return number[x] < number[y]; });
    }
    for (std::size_t r = 0; r < sorted.size();) {
      std::size_t end = r + 1;
      while (end < sorted.size() && number[sorted[end]] == number[sorted[r]]) ++end;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t k = r; k < end; ++k) sum += rec[sorted[k]].p.cast<double>();
      const Eigen::Vector3f c = (sum / double(end - r)).cast<float>();
      float best = std::numeric_limits<float>::max();
      Index bestIndex = 0;
      for (std::size_t k = r; k < end; ++k) {
        const Record& x = rec[sorted[k]];
        const float d2 = (x.p - c).squaredNorm();
        if (d2 < best) {
          best = d2;
          bestIndex = x.index;
        }
      }
      centroids[sl].push_back(c);
      nearests[sl].push_back(bestIndex);
      r = end;
    }
  };
  constexpr double kDenseCells = 1 << 17;
  std::atomic<std::size_t> nextSlab{0};
  parallelFor(kHalves, [&](std::size_t) {
    Work w;
    for (std::size_t sl = nextSlab++; sl < slabsOf; sl = nextSlab++) {
      const std::size_t b = slabStart[sl], e = slabStart[sl + 1];
      if (b == e) continue;
      const double first = std::floor(double(sl) * perSlab);
      const double width = std::ceil(double(sl + 1) * perSlab) - first + 1.0;
      const double cellsHere = width * span[mid] * span[minor];
      const Record* rec = records.get() + b;
      w.number.resize(e - b);
      for (std::size_t k = 0; k < e - b; ++k) {
        const Eigen::Array3d c = cellOf(rec[k].p) - lowest;
        w.number[k] = static_cast<std::uint64_t>(((c[major] - first) * span[mid] + c[mid]) *
                                                     span[minor] + c[minor]);
      }
      if (cellsHere <= std::max(kDenseCells, 4.0 * double(e - b))) {
        if (w.dense.size() < cellsHere) w.dense.resize(static_cast<std::size_t>(cellsHere));
        denseSlab(sl, rec, e - b, w);
      } else {
        sortedSlab(sl, rec, e - b, cellsHere, w.number);
      }
    }
  });
  records.reset();
  std::size_t cells = 0;
  for (const auto& c : centroids) cells += c.size();
  std::vector<Eigen::Vector3f> centroid;
  std::vector<Index> nearest;
  centroid.reserve(cells);
  nearest.reserve(cells);
  for (std::size_t sl = 0; sl < slabsOf; ++sl) {
    centroid.insert(centroid.end(), centroids[sl].begin(), centroids[sl].end());
    nearest.insert(nearest.end(), nearests[sl].begin(), nearests[sl].end());
  }
  PointCloud out = selectPoints(cloud, nearest);
  if (point == VoxelPoint::kCentroid) out.positions = std::move(centroid);
  return out;
}

PointCloud statisticalOutlierFilter(const PointCloud& cloud, int k, double sigma) {
  const std::size_t n = cloud.size();
  if (n <= static_cast<std::size_t>(k)) return cloud;  // too few points to judge any
  const auto kk = static_cast<std::size_t>(k);
  // Cells as wide as the k-th neighbour distance of nearly every point (the 95th percentile):
  // then the 27 cells around a point's own hold its k nearest unless it is in the last 5 %.
  const CellSorted sorted(cloud.positions, knnCell(cloud.positions, kk, 0.95));
  const auto& p = sorted.points;
  const spatial::PointGrid& grid = *sorted.grid;
  const float h = grid.cell();
  const FarNeighbours far(grid, p);
  std::vector<float> mean(n);
  // Cell by cell: the points of the 27 cells around it are gathered once and every point of
  // the cell takes its k nearest from them when the k-th is nearer than the gathered block's
  // edge (any point outside lies further); else (an outlier, a sparse edge) the grid's own
  // search answers. Either way the k smallest distances are the same numbers, summed nearest
  // first, so the means are those of a whole-cloud search.
  forBlocks(grid.cellCount(), [&](std::size_t cb, std::size_t ce) {
    Coordinates near;
    std::vector<float> d2, dist, smallest(kk + 1);
    std::vector<float> top;
    float guess2 = std::numeric_limits<float>::infinity();
    for (std::size_t c = cb; c < ce; ++c) {
      const Eigen::Vector3i v = spatial::unpackVoxel(grid.cellKey(c));
      near.clear();
      std::size_t own = 0;  // where the cell's own points start in `near`
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const std::int64_t o = grid.findCell(v.x() + dx, v.y() + dy, v.z() + dz);
            if (o < 0) continue;
            if (dx == 0 && dy == 0 && dz == 0) own = near.size;
            // In cell order a cell's points are p[first], p[first + 1], ...
            near.append(p.data() + *grid.cellBegin(o),
                        static_cast<std::size_t>(grid.cellEnd(o) - grid.cellBegin(o)));
          }
        }
      }
      near.pad();
      dist.resize(near.x.size());
      d2.resize(near.x.size());
      for (const std::uint32_t* jp = grid.cellBegin(c); jp != grid.cellEnd(c); ++jp) {
        const std::uint32_t j = *jp;
        const Eigen::Vector3f q = p[j];
        double sum = 0;
        bool done = false;
        // Every point outside the 27 cells is at least a cell plus q's distance to its own
        // cell's nearest face away (less the rounding of the cell bounds): only the distances
        // below that can be the k nearest, and they must be k or more.
        const Eigen::Array3f inCell = q.array() - v.cast<float>().array() * h;
        const float toFace = std::max(0.0f, std::min(inCell.minCoeff(), (h - inCell).minCoeff()));
        const float reach = std::max(0.0f, h + toFace - roundingSlack(q, h));
        const float reach2 = reach * reach;
        const std::size_t self = own + static_cast<std::size_t>(jp - grid.cellBegin(c));
        near.squaredDistances(q, dist.data());
        // First only the distances below a guess from the last point's k-th (the points of a
        // cell are alike), fewer to choose from; when fewer than k are below it, all below
        // the reach. The k smallest are the same either way.
        std::size_t m = 0;
        for (const float limit : {std::min(reach2, guess2), reach2}) {
          m = 0;
          for (std::size_t t = 0; t < near.size; ++t) {  // branch-free: most are too far
            const float e = dist[t];
            d2[m] = e;
            m += static_cast<std::size_t>(e < limit) & static_cast<std::size_t>(t != self);
          }
          if (m >= kk || !(limit < reach2)) break;
        }
        if (m >= kk) {
          const auto padded = static_cast<long>((m + 3) & ~std::size_t{3});
          std::fill(d2.begin() + static_cast<long>(m), d2.begin() + padded,
                    std::numeric_limits<float>::infinity());
          smallestByRank(d2.data(), m, kk, smallest.data());
          for (std::size_t t = 0; t < kk; ++t) sum += std::sqrt(static_cast<double>(smallest[t]));
          guess2 = smallest[kk - 1] * 1.5f;
          done = true;
        }
        if (!done) {
          // The k nearest of the 27 cells first (all of them), then the cells beyond.
          m = 0;
          for (std::size_t t = 0; t < near.size; ++t) {
            d2[m] = dist[t];
            m += static_cast<std::size_t>(t != self);
          }
          smallestFirst(d2.data(), m, std::min(m, kk));
          top.assign(d2.begin(), d2.begin() + static_cast<long>(std::min(m, kk)));
          far.kSmallest(q, v, j, kk, top);
          for (const float dd : top) sum += std::sqrt(static_cast<double>(dd));
        }
        mean[sorted.original[j]] = static_cast<float>(sum / double(k));
      }
    }
  }, 64);
  double s = 0, s2 = 0;
  for (float m : mean) {
    s += m;
    s2 += double(m) * m;
  }
  const double mu = s / double(n);
  const double sd = std::sqrt(std::max(0.0, (s2 - s * mu) / double(n - 1)));
  const double limit = mu + sigma * sd;
  std::vector<Index> idx;
  for (std::size_t i = 0; i < n; ++i) {
    if (mean[i] <= limit) idx.push_back(static_cast<Index>(i));
  }
  return selectPoints(cloud, idx);
}

PointCloud radiusOutlierFilter(const PointCloud& cloud, double radius, int minNeighbours) {
  const std::size_t n = cloud.size();
  const float r = static_cast<float>(radius);
  const CellSorted sorted(cloud.positions, r);
  std::vector<std::uint8_t> keep(n, 0);
  const std::size_t need = static_cast<std::size_t>(minNeighbours) + 1;  // itself included
  forBlocks(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) {
      keep[sorted.original[j]] = sorted.grid->countWithin(sorted.points[j], r, need) >= need;
    }
  });
  std::vector<Index> idx;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) idx.push_back(static_cast<Index>(i));
  }
  return selectPoints(cloud, idx);
}

PointCloud mlsFilter(const PointCloud& cloud, double radius, bool quadric) {
  const std::size_t n = cloud.size();
  const float r = static_cast<float>(radius);
  const CellSorted sorted(cloud.positions, r);
  const auto& p = sorted.points;
  // Gaussian weights with a spread of half the radius: a neighbour at the radius weighs e^-4.
  const double invH2 = 4.0 / (radius * radius);
  std::vector<Eigen::Vector3f> moved(cloud.positions);
  forBlocks(n, [&](std::size_t b, std::size_t e) {
    std::vector<std::pair<Eigen::Vector3d, double>> nb;  // offset from the point, weight
    for (std::size_t j = b; j < e; ++j) {
      const Index i = sorted.original[j];
      const Eigen::Vector3f q = p[j];
      nb.clear();
      sorted.grid->forEachWithin(q, r, [&](Index o, float d2) {
        nb.emplace_back((p[o] - q).cast<double>(), std::exp(-double(d2) * invH2));
      });
      if (nb.size() < 3) continue;  // too few neighbours: the point stays where it is
      double wsum = 0;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& [o, w] : nb) {
        c += w * o;
        wsum += w;
      }
      c /= wsum;
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& [o, w] : nb) cov += w * (o - c) * (o - c).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      const Eigen::Vector3d normal = eig.eigenvectors().col(0);
      // The point (at offset 0) in the plane's frame: u, v along it, h off it.
      double height = -c.dot(normal);
      Eigen::Vector3d along = -c - height * normal;  // in-plane offset from the centroid
      if (quadric && nb.size() >= 6) {
        const Eigen::Vector3d e1 = eig.eigenvectors().col(2), e2 = eig.eigenvectors().col(1);
        Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
        for (const auto& [o, w] : nb) {
          const Eigen::Vector3d d = o - c;
          const double u = d.dot(e1), v = d.dot(e2);
          Eigen::Matrix<double, 6, 1> f;
          f << 1.0, u, v, u * u, u * v, v * v;
          A += w * f * f.transpose();
          rhs += w * f * d.dot(normal);
        }
        const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A);
        if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
          const Eigen::Matrix<double, 6, 1> a = ldlt.solve(rhs);
          const double u = along.dot(e1), v = along.dot(e2);
          height = a[0] + a[1] * u + a[2] * v + a[3] * u * u + a[4] * u * v + a[5] * v * v;
          if (std::isfinite(height) && std::abs(height) < radius) {
            moved[i] = (q.cast<double>() + c + along + height * normal).cast<float>();
            continue;
          }
        }
      }
      height = 0.0;  // the plane's projection (also when the quadric is ill-posed)
      moved[i] = (q.cast<double>() + c + along + height * normal).cast<float>();
    }
  });
  PointCloud out = cloud;
  out.positions = std::move(moved);
  return out;
}

PointCloud spacingFilter(const PointCloud& cloud, double spacing) {
  const std::size_t n = cloud.size();
  if (n == 0) return cloud;
  const auto& p = cloud.positions;
  const float s2 = static_cast<float>(spacing * spacing);
  // Cells a hair wider than the spacing, so that a point's conflicts lie in the 27 cells
  // around its own whatever the rounding of its cell. The grid sorts the points by cell once;
  // the greedy pass in point order then looks at a neighbour cell only when it holds a kept
  // point (a bit per cell of the box says which do), and finds its number from a bit per
  // occupied cell of the box and a count of the bits before each word: cells are numbered
  // in key order, x-major as the box's bits, so the count is the number. These few MB stay
  // in cache where the grid's table would not.
  const spatial::PointGrid grid(p, static_cast<float>(spacing * (1.0 + 1e-6)));
  constexpr Index kNone = std::numeric_limits<Index>::max();
  std::vector<Index> cellOf(n);
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    for (const std::uint32_t* i = grid.cellBegin(c); i != grid.cellEnd(c); ++i) {
      cellOf[*i] = static_cast<Index>(c);
    }
    const Eigen::Vector3i v = spatial::unpackVoxel(grid.cellKey(c));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // The box grown by a cell each way, so a neighbour's bit needs no bounds test.
  lo -= Eigen::Vector3i::Ones();
  const Eigen::Array3d dims = (hi - lo).cast<double>().array() + 2.0;
  const bool useBits = dims.prod() <= std::max(double(1 << 24), 16.0 * double(n));
  const auto dy = static_cast<std::size_t>(dims.y()), dz = static_cast<std::size_t>(dims.z());
  const std::size_t words = useBits ? static_cast<std::size_t>(dims.prod()) / 64 + 1 : 0;
  std::vector<std::uint64_t> keptBits(words), cellBits(words);
  std::vector<Index> before(words);  // occupied cells in the words before each
  const auto bitOf = [&](const Eigen::Vector3i& v) {
    const Eigen::Vector3i u = v - lo;
    return (static_cast<std::size_t>(u.x()) * dy + static_cast<std::size_t>(u.y())) * dz +
           static_cast<std::size_t>(u.z());
  };
  if (useBits) {
    for (std::size_t c = 0; c < grid.cellCount(); ++c) {
      const std::size_t bit = bitOf(spatial::unpackVoxel(grid.cellKey(c)));
      cellBits[bit >> 6] |= std::uint64_t{1} << (bit & 63);
    }
    Index count = 0;
    for (std::size_t w = 0; w < words; ++w) {
      before[w] = count;
      count += static_cast<Index>(__builtin_popcountll(cellBits[w]));
    }
  }
  // Kept points by cell as linked lists through `next`, their positions beside them.
  std::vector<Index> head(grid.cellCount(), kNone), next, kept;
  std::vector<Eigen::Vector3f> keptAt;
  const auto clashIn = [&](Index c, const Eigen::Vector3f& q) {
    for (Index k = head[c]; k != kNone; k = next[k]) {
      if ((keptAt[k] - q).squaredNorm() < s2) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& q = p[i];
    const Index own = cellOf[i];
    bool clash = clashIn(own, q);  // the likeliest place of a clash first
    if (!clash) {
      const Eigen::Vector3i v = spatial::unpackVoxel(grid.cellKey(own));
      for (int dx = -1; dx <= 1 && !clash; ++dx) {
        for (int dy2 = -1; dy2 <= 1 && !clash; ++dy2) {
          for (int dz2 = -1; dz2 <= 1 && !clash; ++dz2) {
            if (dx == 0 && dy2 == 0 && dz2 == 0) continue;
            const Eigen::Vector3i u = v + Eigen::Vector3i(dx, dy2, dz2);
            if (useBits) {
              const std::size_t bit = bitOf(u);
              if (!((keptBits[bit >> 6] >> (bit & 63)) & 1)) continue;
              const std::uint64_t below =
                  cellBits[bit >> 6] & ((std::uint64_t{1} << (bit & 63)) - 1);
              const auto rank = static_cast<Index>(__builtin_popcountll(below));
              clash = clashIn(before[bit >> 6] + rank, q);
              continue;
            }
            const std::int64_t o = grid.findCell(u.x(), u.y(), u.z());
            clash = o >= 0 && clashIn(static_cast<Index>(o), q);
          }
        }
      }
    }
    if (clash) continue;
    next.push_back(head[own]);
    head[own] = static_cast<Index>(kept.size());
    kept.push_back(static_cast<Index>(i));
    keptAt.push_back(q);
    if (useBits) {
      const std::size_t bit = bitOf(spatial::unpackVoxel(grid.cellKey(own)));
      keptBits[bit >> 6] |= std::uint64_t{1} << (bit & 63);
    }
  }
  return selectPoints(cloud, kept);
}

PointCloud randomFilter(const PointCloud& cloud, std::size_t count, std::uint64_t seed) {
  const std::size_t n = cloud.size();
  if (count >= n) return cloud;
  // Selection sampling: each point kept with probability (still needed) / (still left), so
  // exactly `count` are kept, in order. Raw 53-bit draws: the same on every standard library.
  std::mt19937_64 rng(seed);
  std::vector<Index> idx;
  idx.reserve(count);
  std::size_t needed = count;
  for (std::size_t i = 0; i < n && needed > 0; ++i) {
    const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
    if (u * static_cast<double>(n - i) < static_cast<double>(needed)) {
      idx.push_back(static_cast<Index>(i));
      --needed;
    }
  }
  return selectPoints(cloud, idx);
}

Result<PointCloud> runFilters(PointCloud cloud, const std::vector<FilterStep>& steps,
                              const SensorOrigins& sensors, std::vector<StepReport>* report,
                              const Progress& progress) {
  for (const auto& s : steps) {
    if (auto st = s.validate(); !st) return st.error();
  }
  if (auto st = cloud.validate(); !st) return st.error();
  std::vector<Index> finite;
  finite.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.positions[i].allFinite()) finite.push_back(static_cast<Index>(i));
  }
  if (finite.size() != cloud.size()) {
    const std::size_t in = cloud.size();
    progress.warn(std::to_string(in - finite.size()) +
                  " points with non-finite coordinates were dropped before filtering");
    cloud = selectPoints(cloud, finite);
    if (report) report->push_back({"finite coordinates", in, cloud.size()});
  }
  std::vector<Index>().swap(finite);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (progress.cancelled()) return Error::cancelled();
    const FilterStep& s = steps[k];
    progress.report(double(k) / double(steps.size()), s.describe());
    const std::size_t in = cloud.size();
    const auto& v = s.values;
    switch (s.kind) {
      case FilterStep::Kind::kRange:
        if (!sensors.byPose.empty()) {
          if (!cloud.has(kPoseId)) {
            return Error::invalid("the range filter from the poses needs each point's pose id");
          }
          for (std::uint32_t id : cloud.poseId) {
            if (!sensors.byPose.count(id)) {
              return Error::invalid("a point names pose " + std::to_string(id) +
                                    ", which the pose list lacks");
            }
          }
        }
        cloud = rangeFilter(cloud, v[0], v[1], sensors);
        break;
      case FilterStep::Kind::kBox:
        cloud = boxFilter(cloud, {v[0], v[1], v[2]}, {v[3], v[4], v[5]});
        break;
      case FilterStep::Kind::kVoxel: {
        if (!cloud.empty()) {
          const Bounds b = cloud.bounds();
          const Eigen::Array3d across = (b.max - b.min).array();
          if (((across / v[0]) + 2.0).prod() >= 9e18) {
            std::ostringstream os;
            os << "the voxel size " << v[0] << " m is too small for a cloud " << across.maxCoeff()
               << " m across (its box would hold more than 9e18 cells)";
            return Error::invalid(os.str());
          }
        }
        cloud = voxelFilter(cloud, v[0], s.voxelPoint, s.gridOrigin);
        break;
      }
      case FilterStep::Kind::kStatistical:
        cloud = statisticalOutlierFilter(cloud, static_cast<int>(v[0]), v[1]);
        break;
      case FilterStep::Kind::kRadius:
        cloud = radiusOutlierFilter(cloud, v[0], static_cast<int>(v[1]));
        break;
      case FilterStep::Kind::kMls: cloud = mlsFilter(cloud, v[0], s.quadric); break;
      case FilterStep::Kind::kSpacing: cloud = spacingFilter(cloud, v[0]); break;
      case FilterStep::Kind::kRandom: {
        const std::size_t count =
            v[0] < 1.0 ? static_cast<std::size_t>(std::llround(v[0] * double(cloud.size())))
                       : static_cast<std::size_t>(v[0]);
        cloud = randomFilter(cloud, count, s.seed);
        break;
      }
    }
    if (report) report->push_back({s.describe(), in, cloud.size()});
  }
  progress.report(1.0, "filtered");
  return cloud;
}

}  // namespace traverse::filters
