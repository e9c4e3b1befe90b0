#include "ColourRange.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::gui {

void ColourRange::add(const float* values, std::size_t count) {
  if (values == nullptr || count == 0) return;
  spans_.push_back({values, count});
  total_ += count;
}

std::pair<double, double> ColourRange::range(double lowFraction, double highFraction) const {
  const std::size_t stride = std::max<std::size_t>(1, (total_ + maxSamples_ - 1) / maxSamples_);
  std::vector<float> sample;
  sample.reserve(std::min(total_, maxSamples_ + spans_.size()));
  for (const Span& span : spans_) {
    for (std::size_t i = 0; i < span.count; i += stride) {
      if (std::isfinite(span.values[i])) sample.push_back(span.values[i]);
    }
  }
  if (sample.empty()) return {0.0, 1.0};
  auto quantile = [&sample](double fraction) {
    const auto k = static_cast<std::size_t>(fraction * static_cast<double>(sample.size() - 1));
    std::nth_element(sample.begin(), sample.begin() + static_cast<std::ptrdiff_t>(k), sample.end());
    return static_cast<double>(sample[k]);
  };
  const double low = quantile(std::clamp(lowFraction, 0.0, 1.0));
  const double high = quantile(std::clamp(highFraction, 0.0, 1.0));
  if (high <= low) return {low - 0.5, low + 0.5};
  return {low, high};
}

}  // namespace traverse::gui
