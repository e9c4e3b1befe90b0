#pragma once
// The value range a colour scale spans: robust percentiles of the values on screen, so a few
// outliers (a stray return 80 m up, one saturated reflector) do not wash out the colours.
#include <cstddef>
#include <utility>
#include <vector>

namespace traverse::gui {

// Collects a bounded, evenly strided sample of several value arrays (at most `maxSamples`
// values in all) and returns its [lowFraction, highFraction] quantiles. NaN and infinite
// values are skipped. An empty sample gives {0, 1}; a constant one gives {v - 0.5, v + 0.5}.
class ColourRange {
 public:
  explicit ColourRange(std::size_t maxSamples = 200000) : maxSamples_(maxSamples) {}

  // Remembers `count` floats starting at `values` (not copied: they must outlive range()).
  void add(const float* values, std::size_t count);
  std::pair<double, double> range(double lowFraction = 0.02, double highFraction = 0.98) const;

 private:
  struct Span {
    const float* values;
    std::size_t count;
  };
  std::vector<Span> spans_;
  std::size_t total_ = 0;
  std::size_t maxSamples_;
};

}  // namespace traverse::gui
