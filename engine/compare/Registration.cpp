#include "compare/Registration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "compare/CoarseAlignment.hpp"
#include "compare/Distances.hpp"
#include "compare/internal/Nearest.hpp"
#include "compare/internal/Sampling.hpp"
#include "core/Parallel.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"
#include "spatial/VoxelKey.hpp"

namespace traverse::compare {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Neighbours = std::vector<std::pair<float, std::uint32_t>>;

// A's normals, computed once per point the first time a pair needs it. Two workers may
// compute the same one; both get the same vector and only the first stores it.
class NormalCache {
 public:
  NormalCache(const PointCloud& a, const spatial::PointGrid& grid, int neighbours)
      : a_(a), grid_(grid), k_(static_cast<std::size_t>(neighbours)),
        state_(new std::atomic<std::uint8_t>[a.size()]), normals_(a.size()) {
    for (std::size_t i = 0; i < a.size(); ++i) state_[i].store(0, std::memory_order_relaxed);
  }

  // False when A has no usable plane there (a lone point, a line).
  bool get(std::uint32_t j, Neighbours& nb, Eigen::Vector3d& n) const {
    if (a_.has(kNormal)) {
      n = a_.normal[j].cast<double>();
      if (n.allFinite() && n.squaredNorm() > 0.25) {
        n.normalize();
        return true;
      }
    }
    const std::uint8_t st = state_[j].load(std::memory_order_acquire);
    if (st == 2) {
      n = normals_[j].cast<double>();
      return true;
    }
    if (st == 3) return false;
    spatial::PlaneFit f = fit(j, k_, nb);
    // Neighbours along one line (a depth camera's quantised rows, a scan line) leave the
    // normal free about it: widen the neighbourhood until it spans a surface.
    for (int widen = 0; widen < 2 && f.count >= 3 && !f.planar(1.0, 0.05); ++widen) {
      f = fit(j, k_ << (2 * (widen + 1)), nb);
    }
    const bool ok = f.valid();
    n = f.normal.cast<float>().cast<double>();  // as stored: the same whoever computes it
    std::uint8_t expected = 0;
    if (state_[j].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      if (ok) normals_[j] = n.cast<float>();
      state_[j].store(ok ? 2 : 3, std::memory_order_release);
    }
    return ok;
  }

 private:
  spatial::PlaneFit fit(std::uint32_t j, std::size_t k, Neighbours& nb) const {
    grid_.kNearest(grid_.point(j), k, 3.0e38f, nb);
    spatial::PlaneMoments m;
    for (const auto& [d2, i] : nb) m.add(grid_.point(i));
    return m.fit();
  }
  const PointCloud& a_;
  const spatial::PointGrid& grid_;
  std::size_t k_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> state_;
  mutable std::vector<Eigen::Vector3f> normals_;
};

struct Pairing {
  std::vector<float> residual;  // per sample, along A's normal; NaN when unpaired
  std::vector<float> distance2; // per sample, point-to-point squared
  std::vector<Eigen::Vector3f> normal;
  std::size_t paired = 0;
  double sumDistance2 = 0.0;
};

constexpr std::size_t kBlocks = 64;

class Icp {
 public:
  Icp(const PointCloud& a, const RegistrationSettings& s)
      : s_(s), grid_(a.positions, internal::gridCell(a.positions)),
        normals_(a, grid_, s.neighbours) {}

  // The samples of B (in A's local frame before T) the next pairs and steps use.
  void use(const std::vector<Eigen::Vector3d>& samples) { samples_ = &samples; }

  // Pairs every sample moved by T (A's local frame) within `reach`.
  Pairing pair(const Eigen::Isometry3d& T, double reach) const {
    Pairing p;
    const auto& samples = *samples_;
    const std::size_t n = samples.size();
    p.residual.assign(n, std::numeric_limits<float>::quiet_NaN());
    p.distance2.assign(n, 0.0f);
    p.normal.assign(n, Eigen::Vector3f::Zero());
    parallelFor(
        kBlocks,
        [&](std::size_t k) {
          Neighbours nb;
          Eigen::Vector3d normal;
          for (std::size_t i = n * k / kBlocks; i < n * (k + 1) / kBlocks; ++i) {
            const Eigen::Vector3d x = T * samples[i];
            const auto found =
                internal::nearestPoint(grid_, x.cast<float>(), static_cast<float>(reach), nb);
            if (found.second < 0) continue;
            const auto j = static_cast<std::uint32_t>(found.second);
            if (!normals_.get(j, nb, normal)) continue;
            p.residual[i] = static_cast<float>(normal.dot(x - grid_.point(j).cast<double>()));
            p.distance2[i] = static_cast<float>((x - grid_.point(j).cast<double>()).squaredNorm());
            p.normal[i] = normal.cast<float>();
          }
        },
        s_.threads);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isnan(p.residual[i])) continue;
      ++p.paired;
      p.sumDistance2 += p.distance2[i];
    }
    return p;
  }

  // One trimmed, Geman-McClure weighted Gauss-Newton step: (rotation vector, translation).
  bool step(const Eigen::Isometry3d& T, const Pairing& p, Vec6& xi) const {
    std::vector<float> absR;
    absR.reserve(p.paired);
    for (const float r : p.residual) {
      if (!std::isnan(r)) absR.push_back(std::abs(r));
    }
    if (absR.size() < 6) return false;
    const std::size_t keep = std::max<std::size_t>(6, static_cast<std::size_t>(
                                                          s_.trim * double(absR.size())));
    std::nth_element(absR.begin(), absR.begin() + (keep - 1), absR.end());
    const float cut = absR[keep - 1];
    std::nth_element(absR.begin(), absR.begin() + (keep / 2), absR.begin() + keep);
    const double sigma = 1.4826 * absR[keep / 2];
    const double scale = std::max(s_.minKernel, s_.kernelScale * sigma);
    const double scale2 = scale * scale;
    std::vector<Mat6> hBlock(kBlocks, Mat6::Zero());
    std::vector<Vec6> gBlock(kBlocks, Vec6::Zero());
    const auto& samples = *samples_;
    const std::size_t n = samples.size();
    parallelFor(
        kBlocks,
        [&](std::size_t k) {
          for (std::size_t i = n * k / kBlocks; i < n * (k + 1) / kBlocks; ++i) {
            const float r = p.residual[i];
            if (std::isnan(r) || std::abs(r) > cut) continue;
            const Eigen::Vector3d x = T * samples[i];
            const Eigen::Vector3d nn = p.normal[i].cast<double>();
            Vec6 J;
            J << x.cross(nn), nn;
            const double u = 1.0 + double(r) * r / scale2;
            const double w = 1.0 / (u * u);
            hBlock[k].noalias() += w * J * J.transpose();
            gBlock[k].noalias() += (w * r) * J;
          }
        },
        s_.threads);
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (std::size_t k = 0; k < kBlocks; ++k) {
      H += hBlock[k];
      g += gBlock[k];
    }
    const Eigen::LDLT<Mat6> ldlt(H);
    if (ldlt.info() != Eigen::Success) return false;
    xi = -ldlt.solve(g);
    return xi.allFinite();
  }

 private:
  const RegistrationSettings& s_;
  const std::vector<Eigen::Vector3d>* samples_ = nullptr;
  spatial::PointGrid grid_;
  NormalCache normals_;
};

Eigen::Isometry3d applyStep(const Vec6& xi, const Eigen::Isometry3d& T) {
  Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.head<3>();
  if (w.norm() > 0.0) d.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  d.translation() = xi.tail<3>();
  Eigen::Isometry3d out = d * T;
  // Re-orthonormalise: many small products drift off a rotation.
  const Eigen::Quaterniond q(out.linear());
  out.linear() = q.normalized().toRotationMatrix();
  return out;
}

}  // namespace

Status RegistrationSettings::validate() const {
  if (!(maxCorrespondence > 0.0) || !std::isfinite(maxCorrespondence)) {
    return Error::invalid("the correspondence distance must be a finite number > 0 m");
  }
  if (!(minCorrespondence > 0.0) || minCorrespondence > maxCorrespondence) {
    return Error::invalid("the smallest correspondence distance must be in (0, " +
                          std::to_string(maxCorrespondence) + "] m");
  }
  if (!(trim > 0.0 && trim <= 1.0)) return Error::invalid("the trim share must be in (0, 1]");
  if (maxIterations < 1) return Error::invalid("ICP needs at least one iteration");
  if (!(kernelScale > 0.0) || !(minKernel > 0.0)) {
    return Error::invalid("the robust kernel's scales must be > 0");
  }
  if (maxSamples < 10) return Error::invalid("ICP needs at least 10 samples of B");
  if (neighbours < 3) return Error::invalid("a normal needs at least 3 neighbours");
  if (!(stopRotation > 0.0) || !(stopTranslation > 0.0)) {
    return Error::invalid("the convergence thresholds must be > 0");
  }
  if (threads < 1) return Error::invalid("threads must be at least 1");
  return {};
}

Result<Registration> registerClouds(const PointCloud& a, const PointCloud& b,
                                    const Eigen::Isometry3d& initial,
                                    const RegistrationSettings& s, const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  TRAVERSE_TRY(checkCloud(a, "the reference cloud A"));
  TRAVERSE_TRY(checkCloud(b, "the registered cloud B"));
  if (!initial.matrix().allFinite()) return Error::invalid("the initial transform is not finite");
  if (a.size() < 3 || b.size() < 3) {
    return Error::invalid("registration needs at least 3 points in each cloud");
  }
  progress.report(0.0, "sampling and indexing");
  const Eigen::Vector3d shift = b.origin - a.origin;
  const auto samplesOf = [&](const std::vector<std::uint32_t>& picked) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(picked.size());
    for (const std::uint32_t i : picked) out.push_back(b.positions[i].cast<double>() + shift);
    return out;
  };
  double voxel = internal::gridCell(b.positions, 1.0);
  auto picked = internal::voxelSample(b.positions, voxel, s.maxSamples, &voxel);
  // In the order of 1 m blocks (then B's order): neighbouring samples query neighbouring
  // cells of A's grid, which stay in cache.
  {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    keyed.reserve(picked.size());
    for (const std::uint32_t i : picked) keyed.emplace_back(spatial::voxelKey(b.positions[i], 1.0f), i);
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t k = 0; k < keyed.size(); ++k) picked[k] = keyed[k].second;
  }
  const auto samples = samplesOf(picked);
  // The first stage's samples: fewer, over the same extent (a coarser voxel over the samples).
  const bool twoStages = s.coarseSamples > 0 && s.coarseSamples < samples.size();
  std::vector<Eigen::Vector3d> coarse;
  if (twoStages) {
    std::vector<Eigen::Vector3f> at;
    at.reserve(picked.size());
    for (const std::uint32_t i : picked) at.push_back(b.positions[i]);
    const double start = voxel * std::sqrt(double(samples.size()) / double(s.coarseSamples));
    for (const std::uint32_t k : internal::voxelSample(at, start, s.coarseSamples)) {
      coarse.push_back(samples[k]);
    }
  }
  Icp icp(a, s);
  // T works in A's local frame on B's points shifted by the two origins' difference.
  const auto toLocal = [&](const Eigen::Isometry3d& T) {
    Eigen::Isometry3d L = T;
    L.translation() = T.linear() * a.origin + T.translation() - a.origin;
    return L;
  };
  Eigen::Isometry3d T = toLocal(initial);
  Registration r;
  r.samples = samples.size();
  double reach = s.maxCorrespondence;
  // Stage 1 (the coarse samples) stops at ten times the thresholds, stage 2 (all) at them;
  // each has maxIterations of its own (a coarse iteration costs a tenth of a fine one). A
  // coarse stage that runs out of pairs or iterations hands on to the fine one.
  struct Stage {
    const std::vector<Eigen::Vector3d>* samples;
    double loose;
  };
  std::vector<Stage> stages;
  if (twoStages) stages.push_back({&coarse, 10.0});
  stages.push_back({&samples, 1.0});
  for (std::size_t st = 0; st < stages.size() && !r.converged; ++st) {
    const bool last = st + 1 == stages.size();
    icp.use(*stages[st].samples);
    for (int it = 0; it < s.maxIterations; ++it) {
      if (progress.cancelled()) return Error::cancelled();
      const Pairing p = icp.pair(T, reach);
      Vec6 xi;
      if (!icp.step(T, p, xi)) {
        if (r.iterations == 0) {
          return Error::invalid("no part of B lies within " +
                                std::to_string(s.maxCorrespondence) +
                                " m of A: the clouds do not overlap from this initial transform");
        }
        break;
      }
      T = applyStep(xi, T);
      ++r.iterations;
      const double rms = std::sqrt(p.sumDistance2 / double(std::max<std::size_t>(1, p.paired)));
      reach = std::clamp(3.0 * rms, s.minCorrespondence, reach);
      progress.report((double(st) + double(it + 1) / s.maxIterations) / double(stages.size()),
                      last ? "ICP (all samples)" : "ICP (coarse samples)");
      const double loose = stages[st].loose;
      if (xi.head<3>().norm() < loose * s.stopRotation &&
          xi.tail<3>().norm() < loose * s.stopTranslation) {
        r.converged = last;
        break;
      }
    }
  }
  icp.use(samples);
  const Pairing last = icp.pair(T, reach);
  if (last.paired == 0) return Error::invalid("ICP lost every pair between B and A");
  r.rmse = std::sqrt(last.sumDistance2 / double(last.paired));
  r.overlap = double(last.paired) / double(samples.size());
  r.T_a_b = T;
  r.T_a_b.translation() = T.translation() - T.linear() * a.origin + a.origin;
  return r;
}

Result<Registration> registerClouds(const PointCloud& a, const PointCloud& b,
                                    const RegistrationSettings& settings,
                                    const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  auto coarse = coarseAlignment(a, b, {}, progress.child(0.0, 0.4));
  if (!coarse && !(settings.icpWhenNoCoarse && coarse.error().kind == ErrorKind::Invalid)) {
    return coarse.error();  // also a cancel
  }
  const Eigen::Isometry3d initial = coarse ? coarse->T_a_b : Eigen::Isometry3d::Identity();
  auto r = registerClouds(a, b, initial, settings, progress.child(0.4, 1.0));
  if (!r) return r;
  r->coarse = coarse.ok();
  if (!coarse) r->warning = coarse.error().message;
  return r;
}

}  // namespace traverse::compare
