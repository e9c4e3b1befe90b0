#pragma once
// The 2D map of the rover's horizontal scanner: a dense grid of `cell`-sized cells (it grows
// to fit what is inserted), each holding the weighted sums of the points that fell in it;
// a cell's point is their weighted mean and its line the PCA of the cells within
// `normalRadius`. Scan-to-map point-to-line ICP on (x, y, yaw) with an odometry prior.
// Each cell also keeps the side its surface was seen from (the sum of the unit directions
// from its points to the scanner), and a line's normal points to that side: a beam does not
// match a line whose surface faces away from it, so the two faces of a thin object (the lab's
// 0.4 m pillars, a wall seen through a door) are not taken for one another when a guess is
// off by about their thickness.
//
// Frames: map points are in the map frame (the horizontal scanner at the first scan);
// scan points in the scanner frame at the scan's stamp (already de-skewed). Units: metres,
// radians. Not thread-safe (the normal cache is filled lazily by const queries).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace traverse::slam::rover {

struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
  Pose2 compose(const Pose2& b) const;  // this * b
  Pose2 inverse() const;
};

struct MatchSettings {
  double cell = 0.05;            // [m] map cell
  double normalRadius = 0.15;    // [m] cells used for a cell's line
  double gateStart = 0.5;        // [m] correspondence gate of the first iteration
  double gateEnd = 0.12;         // [m] ... shrinking to this
  int iterations = 20;
  double rangeNoise = 0.01;      // relative range noise (weights)
  double minSigma = 0.01;        // [m]
  double huber = 2.0;            // in sigmas
  double priorTranslation = 0.3;   // [m/m] odometry prior sigma per metre moved (+ 5 mm)
  double priorYaw = 0.03;        // [rad] odometry prior sigma per scan
  // [1/m^2] a cell whose mean is known this well (1/sigma^2 of the mean: 7 mm) is settled and
  // takes no more points, so later (drifted) scans cannot bend the map they are matched on.
  double settledWeight = 2e4;
  // Only cells on a line pull a beam (corners and sparse cells, whose mean is not where the
  // beam hit, are skipped): for matches without an odometry prior.
  bool linesOnly = false;
};

struct MatchResult {
  Pose2 pose;
  double rmse = 0.0;       // [m] point-to-line residual of the inliers
  double fitness = 0.0;    // share of scan points matched inside the final gate
  double constraint = 0.0; // smallest eigenvalue of the translation block of the Hessian
  // The point-to-line Hessian of the last iteration without the prior (x, y, yaw of the pose
  // in the map frame; every beam counted as independent).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  int iterations = 0;
};

class LineMap2d {
 public:
  explicit LineMap2d(const MatchSettings& settings);
  bool empty() const { return points_ == 0; }
  std::size_t cellsUsed() const { return used_; }
  // Adds scan points (scanner frame) seen from `pose`; weights per point (>0).
  void insert(const std::vector<Eigen::Vector2d>& scan, const std::vector<double>& ranges,
              const Pose2& pose);
  // Aligns `scan` (scanner frame, ranges for the weights) starting from `guess`, with the
  // odometry prior pulling toward `prior` (moved `moved` metres since the last pose; the yaw
  // prior's sigma is `yawSigma` [rad], settings' priorYaw when 0).
  MatchResult match(const std::vector<Eigen::Vector2d>& scan, const std::vector<double>& ranges,
                    const Pose2& guess, const Pose2& prior, double moved,
                    double yawSigma = 0.0) const;
  // Share of `scan` (scanner frame) that lands within `gate` [m] of a map cell from `pose`.
  double overlap(const std::vector<Eigen::Vector2d>& scan, const Pose2& pose, double gate) const;

 private:
  struct Cell {
    double w = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    double vx = 0, vy = 0;  // sum of the unit directions from the points to the scanner
  };
  struct Line {
    bool valid = false, linear = false;
    bool sided = false;  // linear, seen from one side only: `normal` points to it
    Eigen::Vector2d point = Eigen::Vector2d::Zero(), normal = Eigen::Vector2d::UnitX();
  };
  // The line of the nearest cell within `gate` of `p` (map frame) seen from the side of
  // `view` (the unit direction from p to the scanner).
  bool nearest(const Eigen::Vector2d& p, const Eigen::Vector2d& view, double gate,
               Line& out) const;
  const Line& lineOf(int ix, int iy) const;
  bool facesAway(int ix, int iy, const Eigen::Vector2d& view) const;
  void grow(int ix, int iy);
  int index(int ix, int iy) const { return (iy - y0_) * nx_ + (ix - x0_); }
  bool inside(int ix, int iy) const {
    return ix >= x0_ && iy >= y0_ && ix < x0_ + nx_ && iy < y0_ + ny_;
  }

  MatchSettings s_;
  int x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;
  std::vector<Cell> cells_;
  mutable std::vector<Line> lines_;
  mutable std::vector<std::uint8_t> lineReady_;
  std::size_t points_ = 0, used_ = 0;
};

}  // namespace traverse::slam::rover
