#include "compare/CoarseAlignment.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "compare/Distances.hpp"
#include "compare/internal/Sampling.hpp"
#include "segment/Planes.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::compare {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct SimplePlane {
  Eigen::Vector3d normal;
  double d;
  double area;
};

struct Hypothesis {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  double planeScore = 0.0;
};

// The thinned points (in A's local frame) and their largest planes.
// Seed cells of several thinning voxels a side: a wall lying on a cell boundary (an
// axis-aligned building) still gives each half-cell enough points to seed a plane.
Result<std::vector<SimplePlane>> largestPlanes(const std::vector<Eigen::Vector3f>& points,
                                               double voxel, int count,
                                               const Progress& progress) {
  segment::PlaneSettings ps;
  ps.seedCell = std::max(ps.seedCell, 6.0 * voxel);
  ps.occupancyCell = std::max(ps.occupancyCell, 2.0 * voxel);
  auto r = segment::extractPlanes(points, ps, progress);
  if (!r) return r.error();
  std::vector<SimplePlane> planes;
  for (const auto& p : r->planes) planes.push_back({p.normal, p.d, p.area});
  std::stable_sort(planes.begin(), planes.end(),
                   [](const SimplePlane& x, const SimplePlane& y) { return x.area > y.area; });
  // The largest, but at most three in one direction: a floor of parallel walls would
  // otherwise fill the list with one direction and leave no translation across it.
  std::vector<SimplePlane> chosen;
  for (const auto& p : planes) {
    if (chosen.size() == static_cast<std::size_t>(count)) break;
    int parallel = 0;
    for (const auto& q : chosen) parallel += std::abs(p.normal.dot(q.normal)) > 0.985 ? 1 : 0;
    if (parallel < 3) chosen.push_back(p);
  }
  return chosen;
}

// Rotation taking the frame of (b1, b2) onto the frame of (a1, a2).
Eigen::Matrix3d rotationFromPairs(const Eigen::Vector3d& a1, const Eigen::Vector3d& a2,
                                  const Eigen::Vector3d& b1, const Eigen::Vector3d& b2) {
  const auto frame = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    Eigen::Matrix3d F;
    const Eigen::Vector3d w = (v - v.dot(u) * u).normalized();
    F << u, w, u.cross(w);
    return F;
  };
  return frame(a1, a2) * frame(b1, b2).transpose();
}

double planeScore(const std::vector<SimplePlane>& A, const std::vector<SimplePlane>& B,
                  const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const CoarseSettings& s) {
  const double cosTol = std::cos(s.angleTolDeg * kDeg);
  double score = 0.0;
  for (const auto& b : B) {
    const Eigen::Vector3d m = R * b.normal;
    const double e = b.d + m.dot(t);
    for (const auto& a : A) {
      const double c = m.dot(a.normal);
      if (std::abs(c) < cosTol) continue;
      const double sign = c > 0 ? 1.0 : -1.0;
      if (std::abs(sign * e - a.d) < s.offsetTol) {
        score += std::min(a.area, b.area);
        break;
      }
    }
  }
  return score;
}

void hypotheses(const std::vector<SimplePlane>& A, const std::vector<SimplePlane>& B,
                const CoarseSettings& s, std::vector<Hypothesis>& out) {
  const double tol = s.angleTolDeg * kDeg;
  const double cosTol = std::cos(tol);
  const int na = static_cast<int>(A.size()), nb = static_cast<int>(B.size());
  for (int i = 0; i < na; ++i) {
    for (int j = i + 1; j < na; ++j) {
      const double angA = std::acos(std::clamp(A[i].normal.dot(A[j].normal), -1.0, 1.0));
      if (angA < 30 * kDeg || angA > 150 * kDeg) continue;
      const Eigen::Vector3d across = A[i].normal.cross(A[j].normal).normalized();
      for (int k = 0; k < nb; ++k) {
        for (int l = 0; l < nb; ++l) {
          if (k == l) continue;
          for (int signs = 0; signs < 4; ++signs) {
            const double sk = (signs & 1) ? -1.0 : 1.0, sl = (signs & 2) ? -1.0 : 1.0;
            const Eigen::Vector3d bk = sk * B[k].normal, bl = sl * B[l].normal;
            const double angB = std::acos(std::clamp(bk.dot(bl), -1.0, 1.0));
            if (std::abs(angA - angB) > tol) continue;
            const Eigen::Matrix3d R = rotationFromPairs(A[i].normal, A[j].normal, bk, bl);
            for (int p = 0; p < na; ++p) {
              if (std::abs(A[p].normal.dot(across)) < 0.5) continue;
              for (int q = 0; q < nb; ++q) {
                const double c = (R * B[q].normal).dot(A[p].normal);
                if (std::abs(c) < cosTol) continue;
                const double sq = c > 0 ? 1.0 : -1.0;
                Eigen::Matrix3d N;
                N.row(0) = A[i].normal.transpose();
                N.row(1) = A[j].normal.transpose();
                N.row(2) = A[p].normal.transpose();
                const Eigen::Vector3d delta(A[i].d - sk * B[k].d, A[j].d - sl * B[l].d,
                                            A[p].d - sq * B[q].d);
                const Eigen::Vector3d t = N.colPivHouseholderQr().solve(delta);
                Hypothesis h{R, t, planeScore(A, B, R, t, s)};
                out.push_back(h);
              }
            }
          }
        }
      }
    }
  }
}

}  // namespace

Status CoarseSettings::validate() const {
  if (planes < 3) return Error::invalid("the coarse alignment needs at least 3 planes a cloud");
  if (!(angleTolDeg > 0.0 && angleTolDeg < 30.0)) {
    return Error::invalid("the coarse angle tolerance must be in (0, 30) degrees");
  }
  if (!(offsetTol > 0.0) || !(thinning > 0.0)) {
    return Error::invalid("the coarse offset tolerance and thinning must be > 0 m");
  }
  return {};
}

Result<CoarseAlignment> coarseAlignment(const PointCloud& a, const PointCloud& b,
                                        const CoarseSettings& s, const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  TRAVERSE_TRY(checkCloud(a, "the reference cloud A"));
  TRAVERSE_TRY(checkCloud(b, "the registered cloud B"));
  const Eigen::Vector3f shift = (b.origin - a.origin).cast<float>();
  std::vector<Eigen::Vector3f> pa, pb;
  double voxelA = s.thinning, voxelB = s.thinning;
  for (const auto i : internal::voxelSample(a.positions, s.thinning, 400000, &voxelA)) {
    pa.push_back(a.positions[i]);
  }
  for (const auto i : internal::voxelSample(b.positions, s.thinning, 400000, &voxelB)) {
    pb.push_back(b.positions[i] + shift);
  }
  auto planesA = largestPlanes(pa, voxelA, s.planes, progress.child(0.0, 0.4));
  if (!planesA) return planesA.error();
  auto planesB = largestPlanes(pb, voxelB, s.planes, progress.child(0.4, 0.8));
  if (!planesB) return planesB.error();
  CoarseAlignment out;
  out.planesA = static_cast<int>(planesA->size());
  out.planesB = static_cast<int>(planesB->size());
  std::vector<Hypothesis> hs;
  hypotheses(*planesA, *planesB, s, hs);
  out.hypotheses = static_cast<int>(hs.size());
  if (hs.empty()) {
    return Error::invalid("the coarse alignment found no three planes in independent directions "
                          "that both clouds share (A " + std::to_string(out.planesA) + ", B " +
                          std::to_string(out.planesB) + " planes)");
  }
  std::stable_sort(hs.begin(), hs.end(), [](const Hypothesis& x, const Hypothesis& y) {
    return x.planeScore > y.planeScore;
  });
  const spatial::PointGrid grid(pa, static_cast<float>(s.offsetTol));
  const std::size_t stride = std::max<std::size_t>(1, pb.size() / 3000);
  double best = -1.0;
  for (std::size_t h = 0; h < std::min<std::size_t>(hs.size(), 64); ++h) {
    if (progress.cancelled()) return Error::cancelled();
    std::size_t in = 0, all = 0;
    for (std::size_t i = 0; i < pb.size(); i += stride, ++all) {
      const Eigen::Vector3d x = hs[h].R * pb[i].cast<double>() + hs[h].t;
      in += grid.anyWithin(x.cast<float>(), static_cast<float>(s.offsetTol)) ? 1 : 0;
    }
    const double share = double(in) / double(all);
    if (share > best) {
      best = share;
      out.T_a_b.linear() = hs[h].R;
      out.T_a_b.translation() = hs[h].t;
    }
  }
  out.inlierShare = best;
  // From A's local frame (B shifted by the origins' difference) to world coordinates.
  out.T_a_b.translation() =
      out.T_a_b.translation() - out.T_a_b.linear() * a.origin + a.origin;
  progress.report(1.0, "coarse alignment");
  return out;
}

}  // namespace traverse::compare
