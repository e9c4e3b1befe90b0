#pragma once
// Split-and-merge line segmentation of one 2D range profile and its densification (seed 003
// section 3.1, after Borges & Aldon 2000): the profile's consecutive valid beams are cut
// where neighbours are far apart, each run is split recursively at the point farthest from
// its chord while that distance exceeds the tolerance, adjacent collinear pieces are merged,
// and each segment is fitted by total least squares. Densify() inserts `inserts` points
// between every two consecutive beams of a segment (3: 0.25-degree steps for a 1-degree
// scanner), placed on the fitted line; pairs outside any segment get none.
//
// Units: metres in the scanner's own 2D plane. Deterministic, no allocation beyond the
// outputs; thread-safe (pure functions).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace traverse::slam::rover {

struct SplitMergeSettings {
  double baseTolerance = 0.02;    // [m] distance from the chord below which no split
  double rangeTolerance = 0.025;  // [m/m] added per metre of range (the A1's ~1 % noise)
  double maxGap = 0.30;           // [m] consecutive beams farther apart start a new run
  double gapPerMetre = 0.10;      // [m/m] ... plus this per metre of range
  std::size_t minPoints = 4;      // fewest beams in a segment
  double mergeAngleDeg = 3.0;     // [deg] adjacent segments closer than this merge ...
};

struct ProfileSegment {
  std::size_t first = 0, last = 0;  // indices into the profile's points (inclusive)
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit
  double rms = 0.0;                 // [m] perpendicular residuals
  Eigen::Vector2d project(const Eigen::Vector2d& p) const {
    return centroid + direction * direction.dot(p - centroid);
  }
};

// `points`: the profile's valid beams in firing order (scanner 2D frame). Segments are
// ordered and disjoint.
std::vector<ProfileSegment> splitAndMerge(const std::vector<Eigen::Vector2d>& points,
                                          const SplitMergeSettings& settings = {});

struct DensePoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // [m] scanner 2D frame
  double beam = 0.0;  // fractional index into `points` (for the firing time)
  bool inserted = false;
};

// Every original point (raw, unchanged) plus `inserts` points on the fitted line between
// consecutive in-segment beams, in firing order.
std::vector<DensePoint> densify(const std::vector<Eigen::Vector2d>& points,
                                const std::vector<ProfileSegment>& segments, int inserts = 3);

}  // namespace traverse::slam::rover
