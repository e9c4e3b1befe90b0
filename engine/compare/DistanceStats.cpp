#include "compare/DistanceStats.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::compare {

Status StatsSettings::validate() const {
  if (bins < 1 || bins > 1000000) return Error::invalid("the histogram needs 1 to 1000000 bins");
  if (!(significantShare >= 0.0 && significantShare < 1.0)) {
    return Error::invalid("the significant share must be in [0, 1)");
  }
  return {};
}

Result<DistanceStats> distanceStatistics(const std::vector<float>& distances,
                                         const StatsSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  std::vector<float> finite;
  finite.reserve(distances.size());
  for (const float d : distances) {
    if (std::isfinite(d)) finite.push_back(d);
  }
  DistanceStats s;
  s.count = finite.size();
  s.missing = distances.size() - finite.size();
  if (finite.empty()) return Error::invalid("there are no distances to summarise");
  double sum = 0.0, sum2 = 0.0;
  s.min = finite.front();
  s.max = finite.front();
  for (const float f : finite) {
    const double d = f;
    sum += d;
    sum2 += d * d;
    s.min = std::min(s.min, d);
    s.max = std::max(s.max, d);
  }
  const double n = static_cast<double>(s.count);
  s.mean = sum / n;
  s.rms = std::sqrt(sum2 / n);
  double dev2 = 0.0;  // two passes: no cancellation when the spread is small against the mean
  for (const float f : finite) dev2 += (f - s.mean) * (f - s.mean);
  s.std = std::sqrt(dev2 / n);

  const int bins = settings.bins;
  const double width = s.max > 0.0 ? s.max / bins : 0.0;
  s.histogram.resize(bins);
  for (int k = 0; k < bins; ++k) {
    s.histogram[k].from = width * k;
    s.histogram[k].to = k + 1 == bins ? s.max : width * (k + 1);
  }
  for (const float f : finite) {
    const int k = width > 0.0 ? std::min(bins - 1, static_cast<int>(f / width)) : 0;
    ++s.histogram[k].count;
  }

  const auto half = finite.begin() + static_cast<std::ptrdiff_t>(s.count / 2);
  std::nth_element(finite.begin(), half, finite.end());
  s.median = *half;
  if (s.count % 2 == 0) s.median = 0.5 * (s.median + *std::max_element(finite.begin(), half));

  int most = 0;
  for (int k = 1; k < bins; ++k) {
    if (s.histogram[k].count > s.histogram[most].count) most = k;
  }
  s.mostPopulated = {s.histogram[most].to, s.histogram[most].count};
  s.significantCount = std::max<std::size_t>(
      settings.minSignificant, static_cast<std::size_t>(std::ceil(settings.significantShare * n)));
  s.greatest = s.mostPopulated;
  for (int k = bins - 1; k >= 0; --k) {
    if (s.histogram[k].count >= s.significantCount) {
      s.greatest = {s.histogram[k].to, s.histogram[k].count};
      break;
    }
  }
  return s;
}

}  // namespace traverse::compare
