#include "slam/rover/PoseGraph2d.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace traverse::slam::rover {
namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// "Keyframe j seen from keyframe i is z" with information omega.
struct Link {
  std::size_t i = 0, j = 0;
  Pose2 z;
  Eigen::Matrix3d omega = Eigen::Matrix3d::Identity();
  bool robust = true;  // a re-match (Huber); the tracked motion is not
};

std::vector<std::size_t> pickKeyframes(const std::vector<TrackedScan>& scans,
                                       const std::vector<Pose2>& poses, const LoopSettings& s) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (!scans[k].trusted || scans[k].points.empty()) continue;
    if (!out.empty()) {
      const Pose2 rel = poses[out.back()].inverse().compose(poses[k]);
      if (std::hypot(rel.x, rel.y) < s.keyframeDistance && std::abs(rel.yaw) < s.keyframeAngle) {
        continue;
      }
    }
    out.push_back(k);
  }
  return out;
}

// The trusted scans within the window of keyframe scan `kf`, in its frame.
LineMap2d submapOf(std::size_t kf, const std::vector<TrackedScan>& scans,
                   const std::vector<Pose2>& poses, const MatchSettings& m, double window) {
  MatchSettings lines = m;
  lines.linesOnly = true;
  LineMap2d map(lines);
  const Pose2 inv = poses[kf].inverse();
  const double t = scans[kf].stamp;
  std::size_t first = kf;
  while (first > 0 && scans[first - 1].stamp >= t - window) --first;
  for (std::size_t k = first; k < scans.size() && scans[k].stamp <= t + window; ++k) {
    if (scans[k].trusted) map.insert(scans[k].points, scans[k].ranges, inv.compose(poses[k]));
  }
  return map;
}

// One Gauss-Newton solve of the graph over keyframe poses `x` (x[0] fixed).
void solve(std::vector<Pose2>& x, const std::vector<Link>& links, const LoopSettings& s) {
  const int n = static_cast<int>(x.size());
  for (int it = 0; it < s.iterations; ++it) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(3 * n);
    for (const auto& l : links) {
      const Pose2& a = x[l.i];
      const Pose2& b = x[l.j];
      const double c = std::cos(a.yaw), sn = std::sin(a.yaw);
      const Eigen::Vector2d d(b.x - a.x, b.y - a.y);
      Eigen::Vector3d e(c * d.x() + sn * d.y() - l.z.x, -sn * d.x() + c * d.y() - l.z.y,
                        wrap(b.yaw - a.yaw - l.z.yaw));
      Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
      J.block<2, 2>(0, 0) << -c, -sn, sn, -c;
      J.block<2, 1>(0, 2) << -sn * d.x() + c * d.y(), -c * d.x() - sn * d.y();
      J(2, 2) = -1;
      J.block<2, 2>(0, 3) << c, sn, -sn, c;
      J(2, 5) = 1;
      double w = 1.0;
      if (l.robust) {
        const double chi = std::sqrt(std::max(0.0, e.dot(l.omega * e)));
        if (chi > s.huber) w = s.huber / chi;
      }
      const Eigen::Matrix<double, 6, 6> Hl = w * J.transpose() * l.omega * J;
      const Eigen::Matrix<double, 6, 1> gl = w * J.transpose() * l.omega * e;
      const int ia = 3 * static_cast<int>(l.i), ib = 3 * static_cast<int>(l.j);
      H.block<3, 3>(ia, ia) += Hl.block<3, 3>(0, 0);
      H.block<3, 3>(ia, ib) += Hl.block<3, 3>(0, 3);
      H.block<3, 3>(ib, ia) += Hl.block<3, 3>(3, 0);
      H.block<3, 3>(ib, ib) += Hl.block<3, 3>(3, 3);
      g.segment<3>(ia) += gl.head<3>();
      g.segment<3>(ib) += gl.tail<3>();
    }
    H.block<3, 3>(0, 0) += 1e12 * Eigen::Matrix3d::Identity();  // the map frame
    const Eigen::VectorXd delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) return;
    for (int k = 0; k < n; ++k) {
      x[k].x += delta(3 * k);
      x[k].y += delta(3 * k + 1);
      x[k].yaw = wrap(x[k].yaw + delta(3 * k + 2));
    }
    if (delta.lpNorm<Eigen::Infinity>() < 1e-6) return;
  }
}

}  // namespace

std::vector<Pose2> closeLoops(const std::vector<TrackedScan>& scans,
                              const std::vector<Pose2>& poses, const MatchSettings& match,
                              const LoopSettings& s, LoopStats& stats) {
  stats = {};
  const auto kfs = pickKeyframes(scans, poses, s);
  stats.keyframes = kfs.size();
  if (kfs.size() < 3) return poses;
  std::vector<Link> links;
  for (std::size_t a = 0; a + 1 < kfs.size(); ++a) {
    // The tracked motion between consecutive keyframes keeps the graph connected and holds
    // what the re-matches leave free.
    Link l;
    l.i = a;
    l.j = a + 1;
    l.z = poses[kfs[a]].inverse().compose(poses[kfs[a + 1]]);
    const double st = s.odometrySigma + s.odometryPerMetre * std::hypot(l.z.x, l.z.y);
    l.omega = Eigen::Vector3d(1 / (st * st), 1 / (st * st),
                              1 / (s.odometryYawSigma * s.odometryYawSigma))
                  .asDiagonal();
    l.robust = false;
    links.push_back(l);
  }
  for (std::size_t a = 0; a < kfs.size(); ++a) {
    const LineMap2d submap = submapOf(kfs[a], scans, poses, match, s.submapWindow);
    for (std::size_t b = a + 1; b < kfs.size(); ++b) {
      const Pose2 guess = poses[kfs[a]].inverse().compose(poses[kfs[b]]);
      if (std::hypot(guess.x, guess.y) > s.linkRadius) continue;
      if (scans[kfs[b]].stamp - scans[kfs[a]].stamp < s.revisitGap) continue;
      const TrackedScan& scan = scans[kfs[b]];
      // No odometry prior: the link is what the scans alone say.
      const auto m = submap.match(scan.points, scan.ranges, guess, guess, 1e3, 10.0);
      const bool ok = m.fitness >= s.minFitness &&
                      std::hypot(m.pose.x - guess.x, m.pose.y - guess.y) < s.maxCorrection &&
                      std::abs(wrap(m.pose.yaw - guess.yaw)) < s.maxYawCorrection;
      if (!ok) {
        ++stats.rejected;
        continue;
      }
      Link l;
      l.i = a;
      l.j = b;
      l.z = m.pose;
      l.omega = s.informationScale * m.information;
      links.push_back(l);
      ++stats.links;

    }
  }
  std::vector<Pose2> x;
  for (std::size_t k : kfs) x.push_back(poses[k]);
  solve(x, links, s);

  // Each scan follows its surrounding keyframes, blended by time.
  std::vector<Pose2> out(poses.size());
  std::size_t a = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    while (a + 1 < kfs.size() && kfs[a + 1] <= k) ++a;
    auto moved = [&](std::size_t f) {
      return x[f].compose(poses[kfs[f]].inverse().compose(poses[k]));
    };
    const Pose2 pa = moved(a);
    Pose2 p = pa;
    if (kfs[a] < k && a + 1 < kfs.size()) {
      const Pose2 pb = moved(a + 1);
      const double ta = scans[kfs[a]].stamp, tb = scans[kfs[a + 1]].stamp;
      const double f = tb > ta ? std::clamp((scans[k].stamp - ta) / (tb - ta), 0.0, 1.0) : 0.0;
      p = {pa.x + f * (pb.x - pa.x), pa.y + f * (pb.y - pa.y),
           wrap(pa.yaw + f * wrap(pb.yaw - pa.yaw))};
    }
    out[k] = p;
    stats.maxShift = std::max(stats.maxShift, std::hypot(p.x - poses[k].x, p.y - poses[k].y));
    stats.maxYawShift = std::max(stats.maxYawShift, std::abs(wrap(p.yaw - poses[k].yaw)));
  }
  return out;
}

}  // namespace traverse::slam::rover
