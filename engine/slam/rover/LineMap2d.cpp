#include "slam/rover/LineMap2d.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace traverse::slam::rover {
namespace {

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// A line is one-sided when its cells' views lean on average this far (the cosine to its
// normal) to one side; a beam faces away from it when its view leans past grazing by more
// than kGrazing to the other (noise at grazing incidence must not reject a true match).
constexpr double kOneSided = 0.3;
constexpr double kGrazing = 0.2;

}  // namespace

Eigen::Vector2d Pose2::apply(const Eigen::Vector2d& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Pose2 Pose2::compose(const Pose2& b) const {
  const Eigen::Vector2d t = apply({b.x, b.y});
  return {t.x(), t.y(), wrapAngle(yaw + b.yaw)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-(c * x + s * y), -(-s * x + c * y), -yaw};
}

LineMap2d::LineMap2d(const MatchSettings& settings) : s_(settings) {}

void LineMap2d::grow(int ix, int iy) {
  if (inside(ix, iy)) return;
  const int margin = 100;
  int nx0 = nx_ == 0 ? ix - margin : std::min(x0_, ix - margin);
  int ny0 = ny_ == 0 ? iy - margin : std::min(y0_, iy - margin);
  int nx1 = nx_ == 0 ? ix + margin : std::max(x0_ + nx_, ix + margin);
  int ny1 = ny_ == 0 ? iy + margin : std::max(y0_ + ny_, iy + margin);
  std::vector<Cell> cells(static_cast<std::size_t>(nx1 - nx0) * (ny1 - ny0));
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      cells[static_cast<std::size_t>(y + y0_ - ny0) * (nx1 - nx0) + (x + x0_ - nx0)] =
          cells_[static_cast<std::size_t>(y) * nx_ + x];
    }
  }
  cells_ = std::move(cells);
  x0_ = nx0;
  y0_ = ny0;
  nx_ = nx1 - nx0;
  ny_ = ny1 - ny0;
  lines_.assign(cells_.size(), Line{});
  lineReady_.assign(cells_.size(), 0);
}

void LineMap2d::insert(const std::vector<Eigen::Vector2d>& scan,
                       const std::vector<double>& ranges, const Pose2& pose) {
  const int ring = static_cast<int>(std::ceil(s_.normalRadius / s_.cell));
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector2d p = pose.apply(scan[i]);
    const Eigen::Vector2d view = (Eigen::Vector2d(pose.x, pose.y) - p).normalized();
    const int ix = static_cast<int>(std::floor(p.x() / s_.cell));
    const int iy = static_cast<int>(std::floor(p.y() / s_.cell));
    grow(ix - ring - 1, iy - ring - 1);
    grow(ix + ring + 1, iy + ring + 1);
    const double sigma = std::max(s_.minSigma, s_.rangeNoise * ranges[i]);
    const double w = 1.0 / (sigma * sigma);
    Cell& c = cells_[static_cast<std::size_t>(index(ix, iy))];
    if (c.w >= s_.settledWeight) continue;
    if (c.w == 0) ++used_;
    c.w += w;
    c.sx += w * p.x();
    c.sy += w * p.y();
    c.sxx += w * p.x() * p.x();
    c.sxy += w * p.x() * p.y();
    c.syy += w * p.y() * p.y();
    c.vx += view.x();
    c.vy += view.y();
    for (int dy = -ring; dy <= ring; ++dy) {
      for (int dx = -ring; dx <= ring; ++dx) lineReady_[index(ix + dx, iy + dy)] = 0;
    }
    ++points_;
  }
}

const LineMap2d::Line& LineMap2d::lineOf(int ix, int iy) const {
  const int k = index(ix, iy);
  Line& line = lines_[static_cast<std::size_t>(k)];
  if (lineReady_[static_cast<std::size_t>(k)]) return line;
  lineReady_[static_cast<std::size_t>(k)] = 1;
  const Cell& own = cells_[static_cast<std::size_t>(k)];
  line.valid = own.w > 0;
  if (!line.valid) return line;
  line.point = {own.sx / own.w, own.sy / own.w};
  const int ring = static_cast<int>(std::ceil(s_.normalRadius / s_.cell));
  Cell sum;
  Eigen::Vector2d views = Eigen::Vector2d::Zero();  // one unit vector per seen cell
  int occupied = 0;
  for (int dy = -ring; dy <= ring; ++dy) {
    for (int dx = -ring; dx <= ring; ++dx) {
      if (!inside(ix + dx, iy + dy)) continue;
      const Cell& c = cells_[static_cast<std::size_t>(index(ix + dx, iy + dy))];
      if (c.w <= 0) continue;
      // Each cell counts once (its mean), so dense and sparse parts weigh alike.
      const double mx = c.sx / c.w, my = c.sy / c.w;
      sum.w += 1;
      sum.sx += mx;
      sum.sy += my;
      sum.sxx += mx * mx;
      sum.sxy += mx * my;
      sum.syy += my * my;
      if (c.vx != 0 || c.vy != 0) views += Eigen::Vector2d(c.vx, c.vy).normalized();
      ++occupied;
    }
  }
  if (occupied < 3) return line;
  const double mx = sum.sx / sum.w, my = sum.sy / sum.w;
  Eigen::Matrix2d cov;
  cov << sum.sxx / sum.w - mx * mx, sum.sxy / sum.w - mx * my, sum.sxy / sum.w - mx * my,
      sum.syy / sum.w - my * my;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  line.normal = es.eigenvectors().col(0).normalized();
  line.linear = es.eigenvalues()(0) < 0.1 * es.eigenvalues()(1);
  // One-sided when the cells were seen, on average, well off grazing from one side; a thin
  // panel scanned from both sides stays two-sided (matched from either).
  const double side = line.normal.dot(views) / occupied;
  if (side < 0) line.normal = -line.normal;
  line.sided = line.linear && std::abs(side) > kOneSided;
  return line;
}

bool LineMap2d::facesAway(int ix, int iy, const Eigen::Vector2d& view) const {
  const Line& line = lineOf(ix, iy);
  return line.sided && line.normal.dot(view) < -kGrazing;
}

bool LineMap2d::nearest(const Eigen::Vector2d& p, const Eigen::Vector2d& view, double gate,
                        Line& out) const {
  const int ix = static_cast<int>(std::floor(p.x() / s_.cell));
  const int iy = static_cast<int>(std::floor(p.y() / s_.cell));
  const int rings = static_cast<int>(std::ceil(gate / s_.cell));
  double best = gate * gate;
  int bx = 0, by = 0;
  bool found = false;
  for (int r = 0; r <= rings; ++r) {
    for (int dy = -r; dy <= r; ++dy) {
      const bool edgeRow = dy == -r || dy == r;
      for (int dx = -r; dx <= r; dx += edgeRow ? 1 : 2 * r) {
        const int cx = ix + dx, cy = iy + dy;
        if (!inside(cx, cy)) {
          if (r == 0) break;
          continue;
        }
        const Cell& c = cells_[static_cast<std::size_t>(index(cx, cy))];
        if (c.w > 0) {
          const double d2 = (Eigen::Vector2d(c.sx / c.w, c.sy / c.w) - p).squaredNorm();
          if (d2 < best && !facesAway(cx, cy, view)) {
            best = d2;
            bx = cx;
            by = cy;
            found = true;
          }
        }
        if (r == 0) break;
      }
    }
    if (found && std::sqrt(best) < r * s_.cell) break;
  }
  if (!found) return false;
  out = lineOf(bx, by);
  return out.valid;
}

double LineMap2d::overlap(const std::vector<Eigen::Vector2d>& scan, const Pose2& pose,
                          double gate) const {
  if (scan.empty()) return 0.0;
  std::size_t hits = 0;
  Line line;
  for (const auto& p : scan) {
    const Eigen::Vector2d q = pose.apply(p);
    hits += nearest(q, (Eigen::Vector2d(pose.x, pose.y) - q).normalized(), gate, line) ? 1 : 0;
  }
  return static_cast<double>(hits) / static_cast<double>(scan.size());
}

MatchResult LineMap2d::match(const std::vector<Eigen::Vector2d>& scan,
                             const std::vector<double>& ranges, const Pose2& guess,
                             const Pose2& prior, double moved, double yawSigma) const {
  MatchResult res;
  res.pose = guess;
  const double st = s_.priorTranslation * moved + 0.005;
  const double sy = yawSigma > 0 ? yawSigma : s_.priorYaw;
  const double wt = 1.0 / (st * st), wy = 1.0 / (sy * sy);
  for (int it = 0; it < s_.iterations; ++it) {
    const double f = s_.iterations > 1 ? std::min(1.0, it / (0.5 * s_.iterations)) : 1.0;
    const double gate = s_.gateStart + (s_.gateEnd - s_.gateStart) * f;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), Hs = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double c = std::cos(res.pose.yaw), s = std::sin(res.pose.yaw);
    double sq = 0, wsum = 0;
    std::size_t matched = 0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const Eigen::Vector2d q = res.pose.apply(scan[i]);
      const Eigen::Vector2d view = (Eigen::Vector2d(res.pose.x, res.pose.y) - q).normalized();
      Line line;
      if (!nearest(q, view, gate, line)) continue;
      ++matched;
      const Eigen::Vector2d dq(-s * scan[i].x() - c * scan[i].y(),
                               c * scan[i].x() - s * scan[i].y());
      const double sigma = std::max(s_.minSigma, s_.rangeNoise * ranges[i]);
      auto add = [&](const Eigen::Vector2d& n, double weight) {
        const double r = n.dot(q - line.point);
        const double z = std::abs(r) / sigma;
        const double w = weight * (z <= s_.huber ? 1.0 : s_.huber / z) / (sigma * sigma);
        const Eigen::Vector3d J(n.x(), n.y(), n.dot(dq));
        H += w * J * J.transpose();
        g += w * J * r;
        sq += weight * r * r;
        wsum += weight;
      };
      if (line.linear) {
        add(line.normal, 1.0);
      } else if (!s_.linesOnly) {
        add(Eigen::Vector2d::UnitX(), 0.5);
        add(Eigen::Vector2d::UnitY(), 0.5);
      }
    }
    Hs = H;
    // Odometry prior.
    H(0, 0) += wt;
    H(1, 1) += wt;
    H(2, 2) += wy;
    g(0) += wt * (res.pose.x - prior.x);
    g(1) += wt * (res.pose.y - prior.y);
    g(2) += wy * wrapAngle(res.pose.yaw - prior.yaw);
    const Eigen::Vector3d delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) break;
    res.pose.x += delta(0);
    res.pose.y += delta(1);
    res.pose.yaw = wrapAngle(res.pose.yaw + delta(2));
    res.iterations = it + 1;
    res.rmse = wsum > 0 ? std::sqrt(sq / wsum) : 0.0;
    res.fitness = scan.empty() ? 0.0 : static_cast<double>(matched) / scan.size();
    res.information = Hs;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Hs.topLeftCorner<2, 2>());
    res.constraint = matched ? es.eigenvalues()(0) / static_cast<double>(matched) : 0.0;
    if (f >= 1.0 && delta.head<2>().norm() < 1e-4 && std::abs(delta(2)) < 1e-5) break;
  }
  return res;
}

}  // namespace traverse::slam::rover
