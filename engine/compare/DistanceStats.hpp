#pragma once
// The statistics of a set of distances that seed 000 reports (Tables 11-12): mean, standard
// deviation, "most populated distance" and "significant greatest distance" with their counts,
// plus median, rms and the histogram they are read from.
//
// Definitions (our reading of the seed's tables, which print "<0.191" next to a count: the
// upper edge of a histogram class and the points in it; docs/compare.md):
// - histogram: `bins` classes of equal width from 0 to the largest distance (the last one
//   closed: it holds the maximum); a distance d falls in class floor(d / width).
// - mostPopulated: the class holding the most points (the lowest such class on a tie);
//   `distance` is its upper edge, `count` its points.
// - greatest ("significant greatest distance"): the farthest class holding at least
//   max(minSignificant, ceil(significantShare x count)) points, so that a handful of stray
//   points does not make the figure; `distance` is its upper edge, `count` its points. When
//   no class is that full, the most populated class.
// - std: population standard deviation (divided by n); median: the middle value, the mean of
//   the two middle ones for an even count; rms: sqrt(mean of d^2).
// NaN distances (no neighbour within reach) are left out and counted in `missing`. Sums in
// double, in index order: deterministic.
#include <cstddef>
#include <vector>

#include "core/Result.hpp"

namespace traverse::compare {

struct StatsSettings {
  int bins = 100;                  // >= 1 histogram classes
  double significantShare = 1e-5;  // [0, 1) share of the distances a class needs...
  std::size_t minSignificant = 10; // ...and at least this many points, to be "significant"
  Status validate() const;
};

struct HistogramBin {
  double from = 0.0, to = 0.0;  // [m] edges
  std::size_t count = 0;
};

struct DistanceAndCount {
  double distance = 0.0;  // [m] the class's upper edge
  std::size_t count = 0;
};

struct DistanceStats {
  std::size_t count = 0;    // distances used
  std::size_t missing = 0;  // NaN distances left out
  double mean = 0.0, std = 0.0, median = 0.0, rms = 0.0, min = 0.0, max = 0.0;  // [m]
  DistanceAndCount mostPopulated, greatest;
  std::size_t significantCount = 0;  // the count a class needed to be "significant"
  std::vector<HistogramBin> histogram;
};

// Error::invalid for bad settings or when no distance is finite.
Result<DistanceStats> distanceStatistics(const std::vector<float>& distances,
                                         const StatsSettings& settings = {});

}  // namespace traverse::compare
