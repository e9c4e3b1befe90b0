#include "slam/rover/SplitMerge.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace traverse::slam::rover {
namespace {

double tolerance(const SplitMergeSettings& s, const Eigen::Vector2d& p) {
  return s.baseTolerance + s.rangeTolerance * p.norm();
}

ProfileSegment fit(const std::vector<Eigen::Vector2d>& pts, std::size_t a, std::size_t b) {
  ProfileSegment seg;
  seg.first = a;
  seg.last = b;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = a; i <= b; ++i) mean += pts[i];
  mean /= static_cast<double>(b - a + 1);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t i = a; i <= b; ++i) cov += (pts[i] - mean) * (pts[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  seg.centroid = mean;
  seg.direction = es.eigenvectors().col(1).normalized();
  if (seg.direction.dot(pts[b] - pts[a]) < 0) seg.direction = -seg.direction;
  seg.rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)) / static_cast<double>(b - a + 1));
  return seg;
}

// Recursive split of [a, b] at the point farthest from the chord.
void split(const std::vector<Eigen::Vector2d>& pts, std::size_t a, std::size_t b,
           const SplitMergeSettings& s, std::vector<ProfileSegment>& out) {
  if (b < a || b - a + 1 < s.minPoints) return;
  const Eigen::Vector2d d = pts[b] - pts[a];
  const double len = d.norm();
  std::size_t worst = a;
  double worstExcess = 0.0;
  for (std::size_t i = a + 1; i < b; ++i) {
    const Eigen::Vector2d v = pts[i] - pts[a];
    const double dist = len > 1e-9 ? std::abs(d.x() * v.y() - d.y() * v.x()) / len : v.norm();
    const double excess = dist / tolerance(s, pts[i]);
    if (excess > worstExcess) {
      worstExcess = excess;
      worst = i;
    }
  }
  if (worstExcess <= 1.0) {
    out.push_back(fit(pts, a, b));
    return;
  }
  split(pts, a, worst, s, out);
  split(pts, worst + 1, b, s, out);
}

bool collinear(const ProfileSegment& a, const ProfileSegment& b,
               const std::vector<Eigen::Vector2d>& pts, const SplitMergeSettings& s) {
  if (a.last + 1 != b.first) return false;
  const double cosMax = std::cos(s.mergeAngleDeg * M_PI / 180.0);
  if (std::abs(a.direction.dot(b.direction)) < cosMax) return false;
  const Eigen::Vector2d n(-a.direction.y(), a.direction.x());
  return std::abs(n.dot(b.centroid - a.centroid)) <= tolerance(s, b.centroid) &&
         (pts[b.first] - pts[a.last]).norm() <= s.maxGap + s.gapPerMetre * pts[b.first].norm();
}

// Drops end beams that lie off the line fitted to the rest by more than 3 times the rest's
// rms (+1 mm): the chord test lets a corner's first beams of the next wall slip in.
ProfileSegment trimEnds(const std::vector<Eigen::Vector2d>& pts, ProfileSegment seg,
                        const SplitMergeSettings& s) {
  for (int round = 0; round < 4 && seg.last - seg.first + 1 > s.minPoints; ++round) {
    const ProfileSegment head = fit(pts, seg.first + 1, seg.last);
    const ProfileSegment tail = fit(pts, seg.first, seg.last - 1);
    auto off = [](const ProfileSegment& l, const Eigen::Vector2d& p) {
      return (p - l.project(p)).norm();
    };
    const double eFirst = off(head, pts[seg.first]) - 3 * head.rms - 0.001;
    const double eLast = off(tail, pts[seg.last]) - 3 * tail.rms - 0.001;
    if (eFirst <= 0 && eLast <= 0) break;
    seg = eFirst > eLast ? head : tail;
  }
  return seg;
}

}  // namespace

std::vector<ProfileSegment> splitAndMerge(const std::vector<Eigen::Vector2d>& pts,
                                          const SplitMergeSettings& s) {
  std::vector<ProfileSegment> pieces;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= pts.size(); ++i) {
    const bool end = i == pts.size() ||
                     (pts[i] - pts[i - 1]).norm() > s.maxGap + s.gapPerMetre * pts[i].norm();
    if (!end) continue;
    split(pts, start, i - 1, s, pieces);
    start = i;
  }
  std::vector<ProfileSegment> merged;
  for (const auto& p : pieces) {
    if (!merged.empty() && collinear(merged.back(), p, pts, s)) {
      merged.back() = fit(pts, merged.back().first, p.last);
    } else {
      merged.push_back(p);
    }
  }
  for (auto& m : merged) m = trimEnds(pts, m, s);
  return merged;
}

std::vector<DensePoint> densify(const std::vector<Eigen::Vector2d>& pts,
                                const std::vector<ProfileSegment>& segments, int inserts) {
  std::vector<DensePoint> out;
  out.reserve(pts.size() * static_cast<std::size_t>(1 + std::max(inserts, 0)));
  std::size_t seg = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out.push_back({pts[i], static_cast<double>(i), false});
    while (seg < segments.size() && segments[seg].last <= i) ++seg;
    if (seg >= segments.size() || i < segments[seg].first || i + 1 > segments[seg].last) continue;
    const Eigen::Vector2d a = segments[seg].project(pts[i]);
    const Eigen::Vector2d b = segments[seg].project(pts[i + 1]);
    for (int k = 1; k <= inserts; ++k) {
      const double f = static_cast<double>(k) / (inserts + 1);
      out.push_back({a + f * (b - a), static_cast<double>(i) + f, true});
    }
  }
  return out;
}

}  // namespace traverse::slam::rover
