#include "slam/VoxelMap.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace traverse::slam {
namespace {

int cellOf(float v, double voxel) { return static_cast<int>(std::floor(v / voxel)); }

}  // namespace

SweepPoints voxelDownsample(const SweepPoints& in, double voxel) {
  SweepPoints out;
  thread_local spatial::KeyIndex seen;  // reused: one allocation per thread, not per sweep
  seen.clear();
  const bool hasTime = !in.time.empty(), hasNormals = !in.normals.empty();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto& p = in.points[i];
    const auto k = packVoxel(cellOf(p.x(), voxel), cellOf(p.y(), voxel), cellOf(p.z(), voxel));
    if (!seen.insert(k).second) continue;
    out.points.push_back(p);
    if (hasTime) out.time.push_back(in.time[i]);
    if (hasNormals) out.normals.push_back(in.normals[i]);
  }
  return out;
}

Eigen::Isometry3d interpolateMotion(const Eigen::Isometry3d& motion, double s) {
  const Eigen::Quaterniond q(motion.rotation());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::Identity().slerp(s, q).toRotationMatrix();
  T.translation() = s * motion.translation();
  return T;
}

SweepPoints deskew(const SweepPoints& in, const Eigen::Isometry3d& motion, double period,
                   double reference) {
  SweepPoints out = in;
  if (in.time.empty() || !(period > 0)) return out;
  // Per-point slerp is the cost; sample the motion at 64 steps over the sweep instead.
  constexpr int kSteps = 64;
  std::vector<Eigen::Matrix3f> R(kSteps + 1);
  std::vector<Eigen::Vector3f> t(kSteps + 1);
  const Eigen::Isometry3d toReference = interpolateMotion(motion, reference).inverse();
  for (int i = 0; i <= kSteps; ++i) {
    const auto T = toReference * interpolateMotion(motion, static_cast<double>(i) / kSteps);
    R[i] = T.linear().cast<float>();
    t[i] = T.translation().cast<float>();
  }
  const bool hasNormals = !in.normals.empty();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double s = std::clamp(in.time[i] / period, 0.0, 1.0);
    const int k = static_cast<int>(std::lround(s * kSteps));
    out.points[i] = R[k] * in.points[i] + t[k];
    if (hasNormals) out.normals[i] = R[k] * in.normals[i];
  }
  return out;
}

namespace {
// An unused point of a block: farther from any query than any radius.
constexpr float kEmpty = 1e30f;
// Points a cell keeps in its block (the SLAM's maps keep 20 per voxel: all in the block).
constexpr int kBlockPoints = 32;
// A cell's distance bound is scaled down by this before it is compared (float rounding of
// the bound and of a point's distance never lets the bound exceed the distance).
constexpr float kBoundShrink = 0.999f;
}  // namespace

VoxelMap::VoxelMap(double voxel, int maxPerVoxel)
    : voxel_(voxel),
      maxPerVoxel_(maxPerVoxel),
      stride_(static_cast<std::size_t>(std::clamp(maxPerVoxel, 1, kBlockPoints)) + 1) {}

void VoxelMap::insert(const SweepPoints& sweep, const Eigen::Isometry3d& T_map_sensor) {
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_map_sensor.translation().cast<float>();
  const float minGap = static_cast<float>(voxel_) / std::sqrt(static_cast<float>(maxPerVoxel_));
  std::vector<std::uint32_t> touched;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const Eigen::Vector3f p = R * sweep.points[i] + t;
    const auto [c, added] = index_.insert(
        packVoxel(cellOf(p.x(), voxel_), cellOf(p.y(), voxel_), cellOf(p.z(), voxel_)));
    if (added) {
      cells_.emplace_back();
      blocks_.resize(blocks_.size() + stride_, Eigen::Vector3f::Constant(kEmpty));
      blocks_[c * stride_].setZero();
      if (maxPerVoxel_ > kBlockPoints) overflow_.emplace_back();
    }
    auto& cell = cells_[c];
    if (touched.empty() || touched.back() != c) touched.push_back(c);
    const Eigen::Vector3d pd = p.cast<double>();
    cell.sum += pd;
    cell.outer += pd * pd.transpose();
    ++cell.count;
    if (static_cast<int>(cell.kept) >= maxPerVoxel_) continue;
    // Keep the cell's points spread out: skip near-duplicates of what it holds.
    Eigen::Vector3f* points = &blocks_[c * stride_ + 1];
    const std::uint32_t inBlock = std::min<std::uint32_t>(cell.kept, stride_ - 1);
    bool close = false;
    for (std::uint32_t j = 0; j < inBlock && !close; ++j) {
      close = (points[j] - p).squaredNorm() < minGap * minGap;
    }
    if (cell.kept > inBlock) {
      for (const auto& q : overflow_[c]) {
        if (close) break;
        close = (q - p).squaredNorm() < minGap * minGap;
      }
    }
    if (close) continue;
    if (inBlock < stride_ - 1) {
      points[inBlock] = p;
    } else {
      overflow_[c].push_back(p);
    }
    ++cell.kept;
    ++count_;
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (const auto c : touched) fitPlane(c);
}

void VoxelMap::fitPlane(std::uint32_t cell) {
  const Cell& c = cells_[cell];
  Eigen::Vector3f& normal = blocks_[cell * stride_];
  normal.setZero();
  if (c.count < 6) return;
  const Eigen::Vector3d mean = c.sum / c.count;
  const Eigen::Matrix3d cov = c.outer / c.count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  if (ev(0) > 0.1 * ev(1) || ev(1) < 0.05 * ev(2)) return;  // not flat, or a line
  normal = eig.eigenvectors().col(0).cast<float>().normalized();
}

void VoxelMap::removeFar(const Eigen::Vector3d& centre, double radius) {
  const double r2 = radius * radius;
  // A dropped cell's place is taken by the last one (cell order does not matter to queries).
  for (std::size_t c = 0; c < cells_.size();) {
    if ((blocks_[c * stride_ + 1].cast<double>() - centre).squaredNorm() <= r2) {
      ++c;
      continue;
    }
    count_ -= cells_[c].kept;
    const std::size_t last = cells_.size() - 1;
    index_.eraseMovingLast(index_.keys()[c]);
    if (c != last) {
      cells_[c] = cells_[last];
      std::copy_n(blocks_.begin() + static_cast<std::ptrdiff_t>(last * stride_), stride_,
                  blocks_.begin() + static_cast<std::ptrdiff_t>(c * stride_));
      if (!overflow_.empty()) overflow_[c] = std::move(overflow_[last]);
    }
    cells_.pop_back();
    blocks_.resize(last * stride_);
    if (!overflow_.empty()) overflow_.pop_back();
  }
}

VoxelMap::Hit VoxelMap::nearest(const Eigen::Vector3f& q, float maxDistance) const {
  Hit hit;
  // The cells of the box around the sphere of radius maxDistance (3 per axis when the radius
  // is one voxel), in x, y, z order: the nearest point is the first one at the least
  // distance in that order. The cell holding q is searched first, then every other cell
  // only when its distance from q is below the best so far (most are not even looked up);
  // an equal distance in a skipped cell cannot occur (the bound is a lower bound), and one
  // found out of order wins only when it comes first in the x, y, z order, so the hit is
  // the same as a search of every cell in order.
  constexpr int kAxis = 8;  // cells per axis handled here (radius up to 3.5 voxels)
  const Eigen::Vector3f lo = q.array() - maxDistance, hi = q.array() + maxDistance;
  int first[3], count[3], own[3];
  float gap2[3][kAxis];  // per axis and cell, squared distance of q from the cell's slab
  for (int a = 0; a < 3; ++a) {
    first[a] = cellOf(lo[a], voxel_);
    count[a] = cellOf(hi[a], voxel_) - first[a] + 1;
    own[a] = cellOf(q[a], voxel_) - first[a];
    if (count[a] > kAxis) return nearestInBox(q, maxDistance);
    for (int j = 0; j < count[a]; ++j) {
      const double low = (first[a] + j) * voxel_, high = low + voxel_;
      const double d = q[a] < low ? low - q[a] : (q[a] > high ? q[a] - high : 0.0);
      gap2[a][j] = static_cast<float>(d * d);
    }
  }
  float best = maxDistance * maxDistance;
  std::size_t bestOrder = 0;  // x, y, z order of the hit (ties: the earlier one wins)
  const Eigen::Vector3f* bestBlock = nullptr;
  auto search = [&](int i, int j, int k) {
    const std::uint32_t at = index_.find(packVoxel(first[0] + i, first[1] + j, first[2] + k));
    if (at == spatial::KeyIndex::kNone) return;
    const Eigen::Vector3f* block = &blocks_[at * stride_];
    const std::size_t cellOrder =
        ((static_cast<std::size_t>(i) * count[1] + j) * count[2] + k) << 32;
    auto offer = [&](const Eigen::Vector3f& p, std::size_t order) {
      const float d2 = (p - q).squaredNorm();
      if (d2 < best || (d2 == best && bestBlock && order < bestOrder)) {
        best = d2;
        bestOrder = order;
        hit.point = p;
        bestBlock = block;
      }
    };
    std::size_t n = 1;
    for (; n < stride_ && block[n].x() != kEmpty; ++n) offer(block[n], cellOrder + n);
    if (overflow_.empty()) return;
    for (const auto& p : overflow_[at]) offer(p, cellOrder + n++);
  };
  search(own[0], own[1], own[2]);
  for (int i = 0; i < count[0]; ++i) {
    for (int j = 0; j < count[1]; ++j) {
      const float gxy = gap2[0][i] + gap2[1][j];
      if (gxy * kBoundShrink > best) continue;
      for (int k = 0; k < count[2]; ++k) {
        if ((gxy + gap2[2][k]) * kBoundShrink > best) continue;
        if (i == own[0] && j == own[1] && k == own[2]) continue;
        search(i, j, k);
      }
    }
  }
  if (bestBlock) {
    hit.found = true;
    hit.normal = bestBlock[0];
  }
  hit.distance = std::sqrt(best);
  return hit;
}

VoxelMap::Hit VoxelMap::nearestInBox(const Eigen::Vector3f& q, float maxDistance) const {
  Hit hit;
  const Eigen::Vector3f lo = q.array() - maxDistance, hi = q.array() + maxDistance;
  const int x0 = cellOf(lo.x(), voxel_), x1 = cellOf(hi.x(), voxel_);
  const int y0 = cellOf(lo.y(), voxel_), y1 = cellOf(hi.y(), voxel_);
  const int z0 = cellOf(lo.z(), voxel_), z1 = cellOf(hi.z(), voxel_);
  float best = maxDistance * maxDistance;
  const Eigen::Vector3f* bestBlock = nullptr;
  for (int x = x0; x <= x1; ++x) {
    for (int y = y0; y <= y1; ++y) {
      for (int z = z0; z <= z1; ++z) {
        const std::uint32_t at = index_.find(packVoxel(x, y, z));
        if (at == spatial::KeyIndex::kNone) continue;
        const Eigen::Vector3f* block = &blocks_[at * stride_];
        for (std::size_t i = 1; i < stride_ && block[i].x() != kEmpty; ++i) {
          const float d2 = (block[i] - q).squaredNorm();
          if (d2 < best) {
            best = d2;
            hit.point = block[i];
            bestBlock = block;
          }
        }
        if (overflow_.empty()) continue;
        for (const auto& p : overflow_[at]) {
          const float d2 = (p - q).squaredNorm();
          if (d2 < best) {
            best = d2;
            hit.point = p;
            bestBlock = block;
          }
        }
      }
    }
  }
  if (bestBlock) {
    hit.found = true;
    hit.normal = bestBlock[0];
  }
  hit.distance = std::sqrt(best);
  return hit;
}

}  // namespace traverse::slam
