// LineMap2d on synthetic scans: a beam does not match the far face of a thin object (the
// back of a 0.4 m pillar) when the guess puts it near the face the map saw from the front.
#include <gtest/gtest.h>

#include <vector>

#include "slam/rover/LineMap2d.hpp"

namespace traverse::slam::rover {
namespace {

// A face x = `x` (map frame), y in [-1, 1], as a scanner at `pose` sees it (scanner frame).
void faceSeenFrom(double x, const Pose2& pose, std::vector<Eigen::Vector2d>& points,
                  std::vector<double>& ranges) {
  points.clear();
  ranges.clear();
  const Pose2 inv = pose.inverse();
  for (double y = -1.0; y <= 1.0; y += 0.01) {
    points.push_back(inv.apply({x, y}));
    ranges.push_back(points.back().norm());
  }
}

TEST(LineMap2d, BeamsDoNotMatchTheFaceTheMapSawFromTheOtherSide) {
  LineMap2d map(MatchSettings{});
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> ranges;
  faceSeenFrom(0.0, {-2.0, 0.0, 0.0}, pts, ranges);  // the front face, seen from x < 0
  map.insert(pts, ranges, {-2.0, 0.0, 0.0});

  // The same face from the front, 0.3 m off along x: matched and corrected.
  faceSeenFrom(0.0, {-1.5, 0.0, 0.0}, pts, ranges);
  const auto front = map.match(pts, ranges, {-1.2, 0.0, 0.0}, {-1.2, 0.0, 0.0}, 1e3, 10.0);
  EXPECT_GT(front.fitness, 0.9);
  EXPECT_NEAR(front.pose.x, -1.5, 1e-3);

  // The back face x = 0.4 seen from x > 0.4 with a guess 0.3 m off lands 0.1 m from the
  // front face: it must not be pulled onto it (before: the match moved 0.3 m to x = 2.0).
  const Pose2 behind{2.4, 0.0, M_PI};
  faceSeenFrom(0.4, behind, pts, ranges);
  const auto back = map.match(pts, ranges, {2.1, 0.0, M_PI}, {2.1, 0.0, M_PI}, 1e3, 10.0);
  EXPECT_LT(back.fitness, 0.05);
  EXPECT_LT(map.overlap(pts, {2.1, 0.0, M_PI}, 0.15), 0.05);
}

}  // namespace
}  // namespace traverse::slam::rover
