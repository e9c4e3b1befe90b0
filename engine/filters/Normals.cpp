#include "filters/Normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/Parallel.hpp"
#include "spatial/KeyIndex.hpp"
#include "spatial/VoxelKey.hpp"

namespace traverse::filters {
namespace {

// Moments of a voxel's points relative to the voxel's own corner (floats suffice there).
struct Moments {
  std::uint32_t count = 0;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  float xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
};

// One level of the pyramid: voxels of `size`, found by key (spatial::KeyIndex).
struct Level {
  double size = 0;
  spatial::KeyIndex index;
  std::vector<Eigen::Vector3i> cells;
  std::vector<Moments> moments;
  std::vector<std::uint32_t> parent;  // index in the next coarser level

  std::size_t count() const { return cells.size(); }
  std::uint32_t insert(const Eigen::Vector3i& c) {
    const auto [v, added] = index.insert(spatial::packVoxel(c.x(), c.y(), c.z()));
    if (added) {
      cells.push_back(c);
      moments.emplace_back();
    }
    return v;
  }
};

void addPoint(Moments& m, const Eigen::Vector3f& d) {
  ++m.count;
  m.sum += d;
  m.xx += d.x() * d.x();
  m.xy += d.x() * d.y();
  m.xz += d.x() * d.z();
  m.yy += d.y() * d.y();
  m.yz += d.y() * d.z();
  m.zz += d.z() * d.z();
}

// Adds moments `m` taken relative to `corner` into double sums relative to `ref`.
void pool(const Moments& m, const Eigen::Vector3d& shift, double& n, Eigen::Vector3d& s,
          Eigen::Matrix3d& o) {
  const double c = m.count;
  const Eigen::Vector3d ms = m.sum.cast<double>();
  Eigen::Matrix3d mo;
  mo << m.xx, m.xy, m.xz, m.xy, m.yy, m.yz, m.xz, m.yz, m.zz;
  // sum (d + shift)(d + shift)^T = mo + ms shift^T + shift ms^T + c shift shift^T
  o += mo + ms * shift.transpose() + shift * ms.transpose() + c * shift * shift.transpose();
  s += ms + c * shift;
  n += c;
}

struct VoxelPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float ratio = std::numeric_limits<float>::infinity();  // sqrt(l0 / l1): thickness
  float error = std::numeric_limits<float>::infinity();  // sqrt(l0 / (l1 n)): its uncertainty
  std::uint32_t count = 0;
};

}  // namespace

Result<NormalReport> estimateNormals(PointCloud& cloud,
                                     const std::map<std::uint32_t, Eigen::Vector3d>& sensorsByPose,
                                     const NormalSettings& st, const Progress& progress) {
  if (!(st.finestVoxel > 0) || st.scales < 1 || st.scales > 12 || !(st.flatness > 0) || !(st.angleError > 0) ||
      st.minPoints < 3) {
    return Error::invalid("normals need a voxel > 0, 1-12 scales, a flatness > 0 and >= 3 points");
  }
  const std::size_t n = cloud.size();
  NormalReport report;
  report.pointsPerScale.assign(static_cast<std::size_t>(st.scales), 0);
  if (!sensorsByPose.empty()) {
    if (!cloud.has(kPoseId) && n > 0) {
      return Error::invalid("orienting towards the sensor needs each point's pose id");
    }
    for (std::uint32_t id : cloud.poseId) {
      if (!sensorsByPose.count(id)) {
        return Error::invalid("a point names pose " + std::to_string(id) +
                              ", which the pose list lacks");
      }
    }
    report.towardsSensors = true;
  }
  for (const auto& p : cloud.positions) {
    if (!p.allFinite()) return Error::invalid("the cloud has points with non-finite coordinates");
  }
  cloud.normal.assign(n, Eigen::Vector3f::Zero());
  if (n == 0) return report;
  // The pyramid: level 0 from the points, each coarser one from its children.
  std::vector<Level> levels(static_cast<std::size_t>(st.scales));
  std::vector<std::uint32_t> voxelOf(n);
  levels[0].size = st.finestVoxel;
  {
    const float inv = static_cast<float>(1.0 / st.finestVoxel);
    const float size = static_cast<float>(st.finestVoxel);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3i c = spatial::voxelOf(cloud.positions[i], inv);
      const std::uint32_t v = levels[0].insert(c);
      voxelOf[i] = v;
      addPoint(levels[0].moments[v], cloud.positions[i] - c.cast<float>() * size);
    }
  }
  for (std::size_t j = 0; j + 1 < levels.size(); ++j) {
    if (progress.cancelled()) return Error::cancelled();
    Level& fine = levels[j];
    Level& coarse = levels[j + 1];
    coarse.size = fine.size * 2.0;
    fine.parent.resize(fine.count());
    for (std::size_t v = 0; v < fine.count(); ++v) {
      const Eigen::Vector3i c = fine.cells[v];
      const Eigen::Vector3i pc(c.x() >> 1, c.y() >> 1, c.z() >> 1);  // floor halves
      const std::uint32_t p = coarse.insert(pc);
      fine.parent[v] = p;
      // Re-express the child's moments relative to the parent's corner, in float.
      const Eigen::Vector3f shift =
          ((c.cast<double>() * fine.size) - (pc.cast<double>() * coarse.size)).cast<float>();
      const Moments& m = fine.moments[v];
      Moments& to = coarse.moments[p];
      to.count += m.count;
      const float cnt = static_cast<float>(m.count);
      to.xx += m.xx + 2 * m.sum.x() * shift.x() + cnt * shift.x() * shift.x();
      to.xy += m.xy + m.sum.x() * shift.y() + shift.x() * m.sum.y() + cnt * shift.x() * shift.y();
      to.xz += m.xz + m.sum.x() * shift.z() + shift.x() * m.sum.z() + cnt * shift.x() * shift.z();
      to.yy += m.yy + 2 * m.sum.y() * shift.y() + cnt * shift.y() * shift.y();
      to.yz += m.yz + m.sum.y() * shift.z() + shift.y() * m.sum.z() + cnt * shift.y() * shift.z();
      to.zz += m.zz + 2 * m.sum.z() * shift.z() + cnt * shift.z() * shift.z();
      to.sum += m.sum + cnt * shift;
    }
  }
  // Each voxel's plane from its 27-voxel neighbourhood, level by level.
  std::vector<std::vector<VoxelPlane>> planes(levels.size());
  for (std::size_t j = 0; j < levels.size(); ++j) {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(0.1 + 0.8 * double(j) / double(levels.size()), "normals: planes per voxel");
    const Level& L = levels[j];
    planes[j].resize(L.count());
    const std::size_t block = 4096;
    parallelFor((L.count() + block - 1) / block, [&](std::size_t b) {
      for (std::size_t v = b * block; v < std::min(L.count(), (b + 1) * block); ++v) {
        const Eigen::Vector3i c = L.cells[v];
        // The 27 voxels around this one, pooled relative to its corner.
        std::array<const Moments*, 27> around{};
        for (int k = 0; k < 27; ++k) {
          const int dx = k / 9 - 1, dy = (k / 3) % 3 - 1, dz = k % 3 - 1;
          const std::uint32_t e =
              L.index.find(spatial::packVoxel(c.x() + dx, c.y() + dy, c.z() + dz));
          around[static_cast<std::size_t>(k)] =
              e == spatial::KeyIndex::kNone ? nullptr : &L.moments[e];
        }
        // Candidates: the whole 3x3x3 block and the eight 2x2x2 blocks holding this voxel (at
        // a junction of two surfaces one of them lies on this point's surface); the thinnest
        // plane-like one with enough points wins.
        VoxelPlane& out = planes[j][v];
        for (int cand = 0; cand < 9; ++cand) {
          double cnt = 0;
          Eigen::Vector3d s = Eigen::Vector3d::Zero();
          Eigen::Matrix3d o = Eigen::Matrix3d::Zero();
          for (int k = 0; k < 27; ++k) {
            const Moments* m = around[static_cast<std::size_t>(k)];
            if (!m) continue;
            const int dx = k / 9 - 1, dy = (k / 3) % 3 - 1, dz = k % 3 - 1;
            if (cand > 0) {  // corner block: offsets 0 and +-1 towards the corner's signs
              const int sx = (cand - 1) & 1 ? 1 : -1, sy = (cand - 1) & 2 ? 1 : -1,
                        sz = (cand - 1) & 4 ? 1 : -1;
              if ((dx != 0 && dx != sx) || (dy != 0 && dy != sy) || (dz != 0 && dz != sz)) continue;
            }
            pool(*m, Eigen::Vector3d(dx, dy, dz) * L.size, cnt, s, o);
          }
          if (cnt < std::max(3, st.minPoints)) continue;
          const Eigen::Vector3d mean = s / cnt;
          const Eigen::Matrix3d cov = o / cnt - mean * mean.transpose();
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
          eig.computeDirect(cov);
          const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);
          if (!(l[1] > 0)) continue;
          const auto ratio = static_cast<float>(std::sqrt(l[0] / l[1]));
          if (ratio >= out.ratio) continue;
          out.ratio = ratio;
          out.error = static_cast<float>(std::sqrt(l[0] / (l[1] * cnt)));
          out.normal = eig.eigenvectors().col(0).cast<float>();
          out.count = static_cast<std::uint32_t>(cnt);
        }
      }
    });
  }
  // Each point: the finest flat-enough scale of its voxel chain, else the flattest.
  const Bounds b = cloud.bounds();
  const Eigen::Vector3f centre = ((b.min + b.max) / 2.0 - cloud.origin).cast<float>();
  std::vector<Eigen::Vector3f> sensorAt;
  if (report.towardsSensors) {
    sensorAt.assign(sensorsByPose.rbegin()->first + 1, Eigen::Vector3f::Zero());
    for (const auto& [id, w] : sensorsByPose) sensorAt[id] = (w - cloud.origin).cast<float>();
  }
  std::vector<std::uint8_t> chosen(n, 0);
  std::vector<std::uint8_t> flat(n, 0);
  const std::size_t block = 1 << 14;
  parallelFor((n + block - 1) / block, [&](std::size_t bi) {
    for (std::size_t i = bi * block; i < std::min(n, (bi + 1) * block); ++i) {
      std::uint32_t v = voxelOf[i];
      // The finest plane-like scale whose normal is certain enough; else the most certain
      // plane-like one; else the thinnest.
      int best = -1, thinnest = -1;
      float bestError = std::numeric_limits<float>::infinity();
      float bestRatio = std::numeric_limits<float>::infinity();
      for (std::size_t j = 0; j < levels.size(); ++j) {
        const VoxelPlane& pl = planes[j][v];
        if (pl.count >= static_cast<std::uint32_t>(st.minPoints)) {
          if (pl.ratio <= st.flatness && pl.error < bestError) {
            best = static_cast<int>(j);
            bestError = pl.error;
            if (pl.error <= st.angleError) {
              flat[i] = 1;
              break;
            }
          }
          if (pl.ratio < bestRatio) {
            bestRatio = pl.ratio;
            thinnest = static_cast<int>(j);
          }
        }
        if (j + 1 < levels.size()) v = levels[j].parent[v];
      }
      if (best < 0) best = thinnest;
      if (best < 0) continue;  // an isolated point: no normal (zero)
      std::uint32_t w = voxelOf[i];
      for (int j = 0; j < best; ++j) w = levels[static_cast<std::size_t>(j)].parent[w];
      Eigen::Vector3f nrm = planes[static_cast<std::size_t>(best)][w].normal;
      const Eigen::Vector3f& p = cloud.positions[i];
      if (report.towardsSensors) {
        if (nrm.dot(sensorAt[cloud.poseId[i]] - p) < 0) nrm = -nrm;
      } else if (nrm.dot(p - centre) < 0) {
        nrm = -nrm;
      }
      cloud.normal[i] = nrm.normalized();
      chosen[i] = static_cast<std::uint8_t>(best);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (cloud.normal[i].squaredNorm() == 0.0f) continue;
    ++report.pointsPerScale[chosen[i]];
    report.unflat += flat[i] == 0;
  }
  progress.report(1.0, "normals");
  return report;
}

}  // namespace traverse::filters
