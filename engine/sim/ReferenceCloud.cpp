#include "sim/ReferenceCloud.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace traverse::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct Sampler {
  const RayCaster& caster;
  const std::vector<Eigen::Vector3d>& views;
  const ReferenceSettings& s;
  double sinMaxElevation;

  // Can a viewpoint see point p on a surface with outward normal n (either side when
  // `twoSided`)?
  bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& n, bool twoSided,
               std::vector<std::pair<double, int>>& scratch) const {
    scratch.clear();
    for (int v = 0; v < static_cast<int>(views.size()); ++v) {
      const Eigen::Vector3d d = views[v] - p;
      const double dist = d.norm();
      const double facing = twoSided ? std::abs(d.dot(n)) : d.dot(n);
      if (dist > s.maxRange || dist < 1e-3 || facing <= 1e-4 * dist) continue;
      if (std::abs(d.z()) > sinMaxElevation * dist) continue;
      scratch.emplace_back(dist, v);
    }
    const auto k = std::min<std::size_t>(scratch.size(), static_cast<std::size_t>(s.candidates));
    std::partial_sort(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k),
                      scratch.end());
    for (std::size_t i = 0; i < k; ++i) {
      const Eigen::Vector3d& view = views[scratch[i].second];
      const double side = (view - p).dot(n) >= 0 ? 1.0 : -1.0;
      const Eigen::Vector3f from = (p + n * (0.002 * side)).cast<float>();
      if (!caster.occluded(from, view.cast<float>(), 0.001f)) return true;
    }
    return false;
  }

  // Could any viewpoint see some part of the quad (front side, in range)? A cheap cull.
  bool worthSampling(const Quad& q) const {
    const Eigen::Vector3d n = q.normal();
    const Eigen::Vector3d centre = q.corner + (q.edgeU + q.edgeV) / 2;
    const double radius = (q.edgeU + q.edgeV).norm() / 2;
    for (const auto& v : views) {
      const Eigen::Vector3d d = v - centre;
      if ((q.twoSided || d.dot(n) > 1e-4) && d.norm() - radius <= s.maxRange) return true;
    }
    return false;
  }

  void sampleQuad(const Quad& q, PointCloud& out) const {
    if (!worthSampling(q)) return;
    const double lu = q.edgeU.norm(), lv = q.edgeV.norm();
    const int nu = std::max(1, static_cast<int>(std::round(lu / s.spacing)));
    const int nv = std::max(1, static_cast<int>(std::round(lv / s.spacing)));
    const Eigen::Vector3d n = q.normal();
    std::vector<std::pair<double, int>> scratch;
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nv; ++j) {
        const double u = (i + 0.5) / nu, v = (j + 0.5) / nv;
        if (q.triangle && u + v > 1.0) continue;  // the other half of the parallelogram
        const Eigen::Vector3d p = q.corner + q.edgeU * u + q.edgeV * v;
        if (!visible(p, n, q.twoSided, scratch)) continue;
        out.positions.push_back(p.cast<float>());
        out.label.push_back(static_cast<std::uint16_t>(q.surface));
      }
    }
  }
};

}  // namespace

Status ReferenceSettings::validate() const {
  if (!(spacing >= 0.002)) return Error::invalid("the reference spacing must be >= 2 mm");
  if (!(maxRange > 0) || !(viewpointStep > 0) || candidates < 1 || threads < 1) {
    return Error::invalid("reference settings need range, viewpoint step, candidates > 0");
  }
  return Status::success();
}

std::vector<Eigen::Vector3d> viewpointsAlong(const std::vector<Eigen::Vector3d>& positions,
                                             double step) {
  std::vector<Eigen::Vector3d> out;
  double travelled = step;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (i > 0) travelled += (positions[i] - positions[i - 1]).norm();
    if (travelled >= step || i + 1 == positions.size()) {
      out.push_back(positions[i]);
      travelled = 0.0;
    }
  }
  return out;
}

Result<PointCloud> sampleReferenceCloud(const RayCaster& caster,
                                        const std::vector<Eigen::Vector3d>& viewpoints,
                                        const ReferenceSettings& settings,
                                        const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (viewpoints.empty()) return Error::invalid("the reference cloud needs viewpoints");
  const Sampler sampler{caster, viewpoints, settings,
                        std::sin(settings.maxElevationDeg * kDegToRad)};
  const auto& quads = caster.mesh().quads;
  // Quads are handed out one at a time; each quad's points stay in quad order, and the
  // per-quad pieces are concatenated in quad order, so the output is deterministic.
  std::vector<PointCloud> pieces(quads.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  auto worker = [&] {
    for (std::size_t q; !stop && (q = next++) < quads.size();) {
      pieces[q].setFields(kLabel);
      sampler.sampleQuad(quads[q], pieces[q]);
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < settings.threads; ++t) pool.emplace_back(worker);
  while (!stop && next < quads.size()) {
    if (progress.cancelled()) stop = true;
    const std::size_t q = next++;
    if (q >= quads.size()) break;
    pieces[q].setFields(kLabel);
    sampler.sampleQuad(quads[q], pieces[q]);
    progress.report(static_cast<double>(++done) / quads.size(), "sampling the reference");
  }
  for (auto& t : pool) t.join();
  if (stop) return Error::cancelled();
  PointCloud cloud;
  cloud.setFields(kLabel);
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.size();
  cloud.reserve(total);
  for (const auto& p : pieces) {
    cloud.positions.insert(cloud.positions.end(), p.positions.begin(), p.positions.end());
    cloud.label.insert(cloud.label.end(), p.label.begin(), p.label.end());
  }
  return cloud;
}

}  // namespace traverse::sim
