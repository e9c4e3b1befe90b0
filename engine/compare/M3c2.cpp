#include "compare/M3c2.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "compare/Distances.hpp"
#include "compare/internal/Sampling.hpp"
#include "core/Parallel.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::compare {
namespace {

struct Cylinder {
  double mean = 0.0, sigma = 0.0;
  std::uint32_t count = 0;
};

// Positions along `n` of the grid's points in the cylinder through c.
Cylinder project(const spatial::PointGrid& grid, const Eigen::Vector3f& shift,
                 const Eigen::Vector3d& c, const Eigen::Vector3d& n, const M3c2Settings& s) {
  const double r2 = s.projectionRadius * s.projectionRadius;
  const float reach = static_cast<float>(std::sqrt(r2 + s.maxDepth * s.maxDepth));
  const Eigen::Vector3f q = (c.cast<float>() - shift);
  double sum = 0.0, sum2 = 0.0;
  std::uint32_t count = 0;
  grid.forEachWithin(q, reach, [&](std::uint32_t j, float) {
    const Eigen::Vector3d v = (grid.point(j) + shift).cast<double>() - c;
    const double along = v.dot(n);
    if (std::abs(along) > s.maxDepth || v.squaredNorm() - along * along > r2) return;
    sum += along;
    sum2 += along * along;
    ++count;
  });
  Cylinder out;
  out.count = count;
  if (count == 0) return out;
  out.mean = sum / count;
  // The sample standard deviation (n - 1): with the few points of a small cylinder, the
  // population's (n) underestimates the spread and so the level of detection.
  out.sigma = count < 2 ? 0.0
                        : std::sqrt(std::max(0.0, (sum2 - sum * out.mean) / (count - 1.0)));
  return out;
}

}  // namespace

Status M3c2Settings::validate() const {
  if (!(normalRadius > 0.0) || !(projectionRadius > 0.0) || !(maxDepth > 0.0) ||
      !std::isfinite(normalRadius + projectionRadius + maxDepth)) {
    return Error::invalid("the M3C2 normal radius, projection radius and depth must be > 0 m");
  }
  if (!(coreSpacing >= 0.0)) return Error::invalid("the M3C2 core spacing must be >= 0 m");
  if (minPoints < 2) return Error::invalid("an M3C2 cylinder needs at least 2 points a cloud");
  if (!(registrationError >= 0.0)) return Error::invalid("the registration error must be >= 0 m");
  if (threads < 1) return Error::invalid("threads must be at least 1");
  return {};
}

Result<M3c2Result> m3c2(const PointCloud& a, const PointCloud& b, const M3c2Settings& s,
                        const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  TRAVERSE_TRY(checkCloud(a, "the reference cloud A"));
  TRAVERSE_TRY(checkCloud(b, "the compared cloud B"));
  std::vector<std::uint32_t> coreIdx;
  if (s.coreSpacing > 0.0) {
    coreIdx = internal::voxelSample(a.positions, s.coreSpacing, 0);
  } else {
    coreIdx.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) coreIdx[i] = static_cast<std::uint32_t>(i);
  }
  const float cell = static_cast<float>(std::max(s.projectionRadius, s.normalRadius * 0.5));
  const spatial::PointGrid gridA(a.positions, cell);
  const spatial::PointGrid gridB(b.positions, cell);
  // Both clouds in A's local frame: B's points are shifted by the origins' difference.
  const Eigen::Vector3f shiftB = (b.origin - a.origin).cast<float>();
  const std::size_t n = coreIdx.size();
  M3c2Result r;
  r.cores.origin = a.origin;
  r.cores.positions.resize(n);
  r.cores.setFields(kScalar);  // presence is length: after the positions
  r.cores.scalarName = "m3c2_distance";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  r.normal.assign(n, Eigen::Vector3f::Zero());
  r.lod.assign(n, nan);
  r.countA.assign(n, 0);
  r.countB.assign(n, 0);
  r.sigmaA.assign(n, nan);
  r.sigmaB.assign(n, nan);
  r.significant.assign(n, 0);
  const std::size_t blocks = std::min<std::size_t>(n, 256);
  std::atomic<bool> cancelled{false};
  std::atomic<std::size_t> done{0};
  parallelFor(
      blocks,
      [&](std::size_t k) {
        if (cancelled || progress.cancelled()) {
          cancelled = true;
          return;
        }
        for (std::size_t c = n * k / blocks; c < n * (k + 1) / blocks; ++c) {
          const Eigen::Vector3f core = a.positions[coreIdx[c]];
          r.cores.positions[c] = core;
          r.cores.scalar[c] = nan;
          spatial::PlaneMoments m;
          gridA.forEachWithin(core, static_cast<float>(s.normalRadius),
                              [&](std::uint32_t j, float) { m.add(gridA.point(j)); });
          const spatial::PlaneFit f = m.fit();
          if (!f.valid()) continue;
          Eigen::Vector3d normal = f.normal;
          Eigen::Index big = 0;
          normal.cwiseAbs().maxCoeff(&big);
          if (normal[big] < 0) normal = -normal;
          r.normal[c] = normal.cast<float>();
          const Eigen::Vector3d cd = core.cast<double>();
          const Cylinder ca = project(gridA, Eigen::Vector3f::Zero(), cd, normal, s);
          const Cylinder cb = project(gridB, shiftB, cd, normal, s);
          r.countA[c] = ca.count;
          r.countB[c] = cb.count;
          if (ca.count < s.minPoints || cb.count < s.minPoints) continue;
          const double lod =
              1.96 * std::sqrt(ca.sigma * ca.sigma / ca.count + cb.sigma * cb.sigma / cb.count) +
              s.registrationError;
          const double d = cb.mean - ca.mean;
          r.cores.scalar[c] = static_cast<float>(d);
          r.lod[c] = static_cast<float>(lod);
          r.sigmaA[c] = static_cast<float>(ca.sigma);
          r.sigmaB[c] = static_cast<float>(cb.sigma);
          r.significant[c] = std::abs(d) > lod ? 1 : 0;
        }
        progress.report(static_cast<double>(++done) / blocks, "M3C2");
      },
      s.threads);
  if (cancelled) return Error::cancelled();
  for (std::size_t c = 0; c < n; ++c) {
    r.measured += std::isnan(r.cores.scalar[c]) ? 0 : 1;
    r.significantCount += r.significant[c];
  }
  return r;
}

}  // namespace traverse::compare
