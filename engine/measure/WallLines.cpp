#include "measure/WallLines.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "measure/Grid2d.hpp"

namespace traverse::measure {
namespace {

using internal::Grid2d;
using Pts = std::vector<Eigen::Vector2d>;
using Idx = std::vector<std::size_t>;

struct Line {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  Eigen::Vector2d d = Eigen::Vector2d::UnitX();
  double distance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d r = p - c;
    return std::abs(d.x() * r.y() - d.y() * r.x());
  }
};

// Total least squares: the centroid and the principal direction (x >= 0, or +y if vertical).
Line fitLine(const Pts& pts, const Idx& idx) {
  Line line;
  if (idx.empty()) return line;
  for (std::size_t k : idx) line.c += pts[k];
  line.c /= static_cast<double>(idx.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t k : idx) {
    const Eigen::Vector2d r = pts[k] - line.c;
    cov += r * r.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  line.d = eig.eigenvectors().col(1).normalized();
  if (line.d.x() < -1e-12 || (std::abs(line.d.x()) <= 1e-12 && line.d.y() < 0)) line.d = -line.d;
  return line;
}

// Weighted total least squares.
Line fitWeighted(const Pts& pts, const Idx& idx, const std::vector<double>& w) {
  Line line;
  double sum = 0;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    line.c += w[i] * pts[idx[i]];
    sum += w[i];
  }
  if (!(sum > 0)) return fitLine(pts, idx);
  line.c /= sum;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const Eigen::Vector2d r = pts[idx[i]] - line.c;
    cov += w[i] * r * r.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  line.d = eig.eigenvectors().col(1).normalized();
  if (line.d.x() < -1e-12 || (std::abs(line.d.x()) <= 1e-12 && line.d.y() < 0)) line.d = -line.d;
  return line;
}

// Below this residual scale [m] a band counts as exact (sampled surfaces, not noise).
constexpr double kMinScale = 0.001;

// Tukey's biweight cutoff for the residuals of idx about line: 4.685 robust sigmas.
double tukeyCutoff(const Pts& pts, const Idx& idx, const Line& line) {
  std::vector<double> r;
  r.reserve(idx.size());
  for (std::size_t k : idx) r.push_back(line.distance(pts[k]));
  const auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return 4.685 * std::max(1.4826 * *mid, kMinScale);
}

// A line that follows the majority of the band: a closed door leaf set 1 cm back, or a
// skirting, inside the tolerance must not tilt the wall (iteratively reweighted, Tukey).
Line fitRobust(const Pts& pts, const Idx& idx) {
  Line line = fitLine(pts, idx);
  if (idx.size() < 3) return line;
  std::vector<double> w(idx.size());
  for (int iter = 0; iter < 8; ++iter) {
    const double c = tukeyCutoff(pts, idx, line);
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const double u = line.distance(pts[idx[i]]) / c;
      w[i] = u < 1 ? (1 - u * u) * (1 - u * u) : 0.0;
    }
    const Line next = fitWeighted(pts, idx, w);
    const bool done = (next.c - line.c).norm() < 1e-7 && (next.d - line.d).norm() < 1e-9;
    line = next;
    if (done) break;
  }
  return line;
}

double rmsOf(const Pts& pts, const Idx& idx, const Line& line) {
  double s = 0;
  for (std::size_t k : idx) s += std::pow(line.distance(pts[k]), 2);
  return idx.empty() ? 0.0 : std::sqrt(s / static_cast<double>(idx.size()));
}

class Extractor {
 public:
  Extractor(const Pts& points, const WallLineSettings& s) : all_(points), s_(s) { thin(); }

  std::vector<WallLine> run() {
    Grid2d grid(all_, reps_, std::max(s_.maxGap, s_.neighbourRadius));
    std::vector<Idx> pieces;
    assigned_.assign(all_.size(), false);
    visit_.assign(all_.size(), -1);
    // Round 2 rescores the seeds on what round 1 left: a short jamb between two corners
    // only looks straight once the walls it touches have taken their points.
    for (int round = 0; round < 2; ++round) {
      for (std::size_t seed : seedOrder(grid)) {
        if (assigned_[seed]) continue;
        Idx members = grow(grid, seed);
        if (!acceptable(members)) continue;
        for (std::size_t k : members) assigned_[k] = true;
        pieces.push_back(std::move(members));
      }
    }
    mergeCollinear(pieces);
    return finish(pieces);
  }

 private:
  void thin() {
    std::unordered_map<std::int64_t, std::size_t> repOfCell;
    repOf_.resize(all_.size());
    for (std::size_t i = 0; i < all_.size(); ++i) {
      const auto key = internal::cellKey(static_cast<std::int64_t>(std::floor(all_[i].x() / s_.cell)),
                                         static_cast<std::int64_t>(std::floor(all_[i].y() / s_.cell)));
      const auto [it, fresh] = repOfCell.emplace(key, i);
      if (fresh) reps_.push_back(i);
      repOf_[i] = it->second;
    }
  }

  // Representatives sorted by the residual of their neighbourhood's line: walls first.
  Idx seedOrder(const Grid2d& grid) const {
    std::vector<std::pair<double, std::size_t>> scored;
    for (std::size_t r : reps_) {
      if (assigned_[r]) continue;
      Idx near;
      grid.forNear(all_[r], s_.neighbourRadius, [&](std::size_t k) {
        if (!assigned_[k]) near.push_back(k);
      });
      if (near.size() < 3) continue;
      const double rms = rmsOf(all_, near, fitLine(all_, near));
      if (rms <= s_.tolerance * 0.5) scored.emplace_back(rms, r);
    }
    std::sort(scored.begin(), scored.end());
    Idx order;
    for (const auto& sr : scored) order.push_back(sr.second);
    return order;
  }

  Idx grow(const Grid2d& grid, std::size_t seed) {
    Idx near;
    grid.forNear(all_[seed], s_.neighbourRadius, [&](std::size_t k) {
      if (!assigned_[k]) near.push_back(k);
    });
    Line line = fitLine(all_, near);
    Idx members;
    for (int pass = 0; pass < 3; ++pass) {
      members = flood(grid, seed, line, pass == 0);
      const Line refit = fitRobust(all_, members);
      const bool stable = (refit.c - line.c).norm() < 1e-6 && (refit.d - line.d).norm() < 1e-9;
      line = refit;
      if (stable && pass > 0) break;
    }
    return members;
  }

  // Breadth-first through unassigned neighbours within maxGap lying within tolerance of the
  // line; `adapt` refits the line each time the piece doubles so long walls follow their
  // own direction rather than the seed's.
  Idx flood(const Grid2d& grid, std::size_t seed, Line& line, bool adapt) {
    ++stamp_;
    Idx members{seed};
    visit_[seed] = stamp_;
    std::deque<std::size_t> queue{seed};
    std::size_t lastFit = 1;
    while (!queue.empty()) {
      const std::size_t q = queue.front();
      queue.pop_front();
      grid.forNear(all_[q], s_.maxGap, [&](std::size_t k) {
        if (assigned_[k] || visit_[k] == stamp_ || line.distance(all_[k]) > s_.tolerance) return;
        visit_[k] = stamp_;
        members.push_back(k);
        queue.push_back(k);
      });
      if (adapt && members.size() >= 8 && members.size() >= 2 * lastFit) {
        line = fitLine(all_, members);
        lastFit = members.size();
      }
    }
    return members;
  }

  static std::pair<double, double> extent(const Pts& pts, const Idx& idx, const Line& line) {
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (std::size_t k : idx) {
      const double t = line.d.dot(pts[k] - line.c);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    return {lo, hi};
  }

  bool acceptable(const Idx& members) const {
    if (members.size() < s_.minPoints) return false;
    const auto [lo, hi] = extent(all_, members, fitLine(all_, members));
    return hi - lo >= s_.minLength;
  }

  bool mergeable(const Idx& a, const Idx& b) const {
    const Line la = fitLine(all_, a), lb = fitLine(all_, b);
    const double sinAngle = std::abs(la.d.x() * lb.d.y() - la.d.y() * lb.d.x());
    if (sinAngle > std::sin(s_.mergeAngleDeg * M_PI / 180.0)) return false;
    const auto [a0, a1] = extent(all_, a, la);
    const auto [b0, b1] = extent(all_, b, lb);
    for (double t : {b0, b1}) {
      if (la.distance(lb.c + lb.d * t) > s_.mergeOffset) return false;
    }
    for (double t : {a0, a1}) {
      if (lb.distance(la.c + la.d * t) > s_.mergeOffset) return false;
    }
    const auto [p0, p1] = extent(all_, b, la);  // b's interval on a's axis
    return std::max({p0 - a1, a0 - p1, 0.0}) <= s_.mergeGap;
  }

  void mergeCollinear(std::vector<Idx>& pieces) const {
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t i = 0; i < pieces.size() && !changed; ++i) {
        for (std::size_t j = i + 1; j < pieces.size() && !changed; ++j) {
          if (!mergeable(pieces[i], pieces[j])) continue;
          pieces[i].insert(pieces[i].end(), pieces[j].begin(), pieces[j].end());
          pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(j));
          changed = true;
        }
      }
    }
  }

  // Hands every section point to its cell's piece and fits the final lines on all of them.
  std::vector<WallLine> finish(const std::vector<Idx>& pieces) const {
    std::vector<long> pieceOfRep(all_.size(), -1);
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      for (std::size_t k : pieces[p]) pieceOfRep[k] = static_cast<long>(p);
    }
    std::vector<Idx> full(pieces.size());
    std::vector<Line> lines;
    for (const auto& piece : pieces) lines.push_back(fitRobust(all_, piece));
    for (std::size_t i = 0; i < all_.size(); ++i) {
      const long p = pieceOfRep[repOf_[i]];
      if (p >= 0 && lines[p].distance(all_[i]) <= s_.tolerance) full[p].push_back(i);
    }
    std::vector<WallLine> out;
    for (auto& idx : full) {
      if (!idx.empty()) out.push_back(makeWall(std::move(idx)));
    }
    std::stable_sort(out.begin(), out.end(), [](const WallLine& a, const WallLine& b) {
      return a.pointCount > b.pointCount;
    });
    return out;
  }

  WallLine makeWall(Idx idx) const {
    const Line line = fitRobust(all_, idx);
    WallLine w;
    w.centroid = line.c;
    w.direction = line.d;
    w.normal = {-line.d.y(), line.d.x()};
    const auto [lo, hi] = extent(all_, idx, line);
    w.from = line.c + line.d * lo;
    w.to = line.c + line.d * hi;
    std::vector<double> residual;
    residual.reserve(idx.size());
    for (std::size_t k : idx) residual.push_back(w.normal.dot(all_[k] - line.c));
    // rms of the inliers (what the line was fitted to); spread of the whole band.
    const double cutoff = tukeyCutoff(all_, idx, line);
    Idx inliers;
    for (std::size_t k : idx) {
      if (line.distance(all_[k]) < cutoff) inliers.push_back(k);
    }
    w.rms = rmsOf(all_, inliers, line);
    std::sort(residual.begin(), residual.end());
    const auto at = [&](double q) {
      return residual[static_cast<std::size_t>(std::round(q * (residual.size() - 1)))];
    };
    w.spread = at(0.95) - at(0.05);
    w.pointCount = idx.size();
    std::sort(idx.begin(), idx.end());
    w.points = std::move(idx);
    return w;
  }

  const Pts& all_;
  const WallLineSettings& s_;
  Idx reps_;
  Idx repOf_;
  std::vector<bool> assigned_;
  std::vector<long> visit_;
  long stamp_ = 0;
};

}  // namespace

Status WallLineSettings::validate() const {
  if (!(tolerance > 0) || !(neighbourRadius > 0) || !(maxGap > 0) || !(cell > 0)) {
    return Error::invalid("wall line tolerance, radius, gap and cell must all be > 0");
  }
  if (!(minLength >= 0) || !(mergeOffset >= 0) || !(mergeGap >= 0) ||
      !(mergeAngleDeg >= 0 && mergeAngleDeg < 90)) {
    return Error::invalid("wall line merge settings must be >= 0 (angle below 90 degrees)");
  }
  return {};
}

double WallLine::segmentDistance(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = to - from;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - from).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (from + d * t)).norm();
}

Result<std::vector<WallLine>> extractWallLines(const std::vector<Eigen::Vector2d>& points,
                                               const WallLineSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  for (const auto& p : points) {
    if (!p.allFinite()) return Error::invalid("a section point has a non-finite coordinate");
  }
  return Extractor(points, settings).run();
}

}  // namespace traverse::measure
