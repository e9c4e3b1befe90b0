#include "filters/SweepImages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace traverse::filters {

namespace {
constexpr float kMinRange = 0.3f;        // [m] closer returns are the rig itself
constexpr float kRangeUnit = 0.01f;      // [m] per count of a pixel's range
constexpr float kElevationUnit = 1e-4f;  // [rad] per count of a pixel's elevation
constexpr int kSectors = 36;             // azimuth sectors of the rows' elevations

// atan2 within 1e-5 rad (a 7th-order odd polynomial on [0, 1] and the octant's symmetries):
// enough for 0.2 deg pixels, and without the library call's cost in the lookups' loop.
inline float fastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (hi == 0.0f) return 0.0f;
  const float a = lo / hi, a2 = a * a;
  float r = a * (0.99997726f + a2 * (-0.33262347f + a2 * (0.19354346f + a2 * (-0.11643287f +
                                     a2 * (0.05265332f + a2 * -0.01172120f)))));
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0) r = 3.14159274f - r;
  return y < 0 ? -r : r;
}
}  // namespace

struct SweepImages::Image {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  // Rows with returns, by elevation: (mean elevation [rad], row).
  std::vector<std::pair<float, int>> byElevation;
  // The rows' mean elevation per azimuth sector (kSectors x byElevation.size(), in the order
  // of byElevation): a deskewed ring tilts with the motion over the sweep.
  std::vector<float> sectorElevation;
  float maxTilt = 0;  // [rad] the largest gap between a row's sector elevation and its mean
  std::vector<std::uint16_t> range;     // rows x bins, 0 = no return
  std::vector<std::int16_t> elevation;  // of the pixel's return
};

SweepImages::SweepImages(std::size_t sweepCount, int azimuthBins, int rowsHint,
                         std::size_t maxBytes)
    : bins_(std::max(8, azimuthBins)), images_(sweepCount), quick_(sweepCount) {
  const std::size_t perSweep =
      static_cast<std::size_t>(std::max(1, rowsHint)) * static_cast<std::size_t>(bins_) * 4;
  const std::size_t total = perSweep * std::max<std::size_t>(1, sweepCount);
  stride_ = std::max<std::size_t>(1, (total + maxBytes - 1) / std::max<std::size_t>(1, maxBytes));
}

SweepImages::~SweepImages() = default;
SweepImages::SweepImages(SweepImages&&) noexcept = default;
SweepImages& SweepImages::operator=(SweepImages&&) noexcept = default;

void SweepImages::add(std::size_t k, const Eigen::Isometry3f& sensorToMap,
                      const std::vector<Eigen::Vector3f>& points,
                      const std::vector<std::uint16_t>& ring) {
  if (k >= images_.size() || k % stride_ != 0 || points.empty() || ring.size() != points.size()) {
    return;
  }
  const int rows = 1 + *std::max_element(ring.begin(), ring.end());
  if (rows > 512) return;  // not a ring number
  auto image = std::make_unique<Image>();
  image->origin = sensorToMap.translation();
  const std::size_t pixels = static_cast<std::size_t>(rows) * static_cast<std::size_t>(bins_);
  image->range.assign(pixels, 0);
  image->elevation.assign(pixels, 0);
  std::vector<double> sum(static_cast<std::size_t>(rows), 0.0);
  std::vector<std::size_t> count(static_cast<std::size_t>(rows), 0);
  std::vector<double> sectorSum(static_cast<std::size_t>(rows) * kSectors, 0.0);
  std::vector<std::size_t> sectorCount(static_cast<std::size_t>(rows) * kSectors, 0);
  const int binsPerSector = (bins_ + kSectors - 1) / kSectors;
  const float perRadian = static_cast<float>(bins_) / (2.0f * static_cast<float>(M_PI));
  const float maxRange = kRangeUnit * std::numeric_limits<std::uint16_t>::max();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    const float r = p.norm();
    if (!(r >= kMinRange && r < maxRange)) continue;
    const float horizontal = std::hypot(p.x(), p.y());
    const float el = fastAtan2(p.z(), horizontal);
    const int bin = std::min(
        bins_ - 1, static_cast<int>((fastAtan2(p.y(), p.x()) + static_cast<float>(M_PI)) * perRadian));
    const std::size_t px = static_cast<std::size_t>(ring[i]) * static_cast<std::size_t>(bins_) +
                           static_cast<std::size_t>(std::max(0, bin));
    const auto units = static_cast<std::uint16_t>(std::max(1.0f, std::round(r / kRangeUnit)));
    sum[ring[i]] += el;
    ++count[ring[i]];
    const std::size_t sector = static_cast<std::size_t>(ring[i]) * kSectors +
                               static_cast<std::size_t>(std::max(0, bin) / binsPerSector);
    sectorSum[sector] += el;
    ++sectorCount[sector];
    if (image->range[px] != 0 && image->range[px] <= units) continue;
    image->range[px] = units;
    image->elevation[px] = static_cast<std::int16_t>(std::round(el / kElevationUnit));
  }
  for (int row = 0; row < rows; ++row) {
    if (count[static_cast<std::size_t>(row)] == 0) continue;
    image->byElevation.emplace_back(
        static_cast<float>(sum[static_cast<std::size_t>(row)] /
                           static_cast<double>(count[static_cast<std::size_t>(row)])),
        row);
  }
  if (image->byElevation.empty()) return;
  std::sort(image->byElevation.begin(), image->byElevation.end());
  const std::size_t used = image->byElevation.size();
  image->sectorElevation.resize(used * kSectors);
  for (int sector = 0; sector < kSectors; ++sector) {
    for (std::size_t j = 0; j < used; ++j) {
      const auto at = static_cast<std::size_t>(image->byElevation[j].second) * kSectors +
                      static_cast<std::size_t>(sector);
      float& el = image->sectorElevation[static_cast<std::size_t>(sector) * used + j];
      el = sectorCount[at] > 0 ? static_cast<float>(sectorSum[at] / static_cast<double>(sectorCount[at]))
                               : image->byElevation[j].first;
      image->maxTilt = std::max(image->maxTilt, std::abs(el - image->byElevation[j].first));
    }
  }
  Quick& q = quick_[k];
  const Eigen::Matrix4f mapToSensor = sensorToMap.inverse().matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) q.mapToSensor[4 * r + c] = mapToSensor(r, c);
  }
  q.maxTilt = image->maxTilt;
  q.rows = used <= static_cast<std::size_t>(Quick::kRows) ? static_cast<int>(used) : 0;
  for (int j = 0; j < q.rows; ++j) q.mean[j] = image->byElevation[static_cast<std::size_t>(j)].first;
  images_[k] = std::move(image);
}

std::optional<SweepImages::Beam> SweepImages::beamNear(std::size_t k, const Eigen::Vector3f& x,
                                                      float within) const {
  if (k >= quick_.size() || quick_[k].rows < 0) return std::nullopt;
  const Quick& q = quick_[k];
  const float* m = q.mapToSensor;
  const Eigen::Vector3f y(m[0] * x.x() + m[1] * x.y() + m[2] * x.z() + m[3],
                          m[4] * x.x() + m[5] * x.y() + m[6] * x.z() + m[7],
                          m[8] * x.x() + m[9] * x.y() + m[10] * x.z() + m[11]);
  const float r = y.norm();
  if (r < kMinRange) return std::nullopt;
  const float horizontal = std::sqrt(y.x() * y.x() + y.y() * y.y());
  const float el = fastAtan2(y.z(), horizontal);
  const float slack = within / r + 0.002f;
  if (q.rows > 0 && within < std::numeric_limits<float>::infinity()) {
    // Most lookups end here: no row's mean comes within the rows' tilt of x's elevation.
    float gap = std::numeric_limits<float>::infinity();
    for (int j = 0; j < q.rows; ++j) gap = std::min(gap, std::abs(el - q.mean[j]));
    if (gap - q.maxTilt > slack) return std::nullopt;
  }
  const Image& im = *images_[k];
  const float perRadian = static_cast<float>(bins_) / (2.0f * static_cast<float>(M_PI));
  const float az = fastAtan2(y.y(), y.x());
  const int bin = std::min(bins_ - 1, static_cast<int>((az + static_cast<float>(M_PI)) * perRadian));
  // The row whose elevation in this azimuth sector is nearest.
  const std::size_t used = im.byElevation.size();
  const int binsPerSector = (bins_ + kSectors - 1) / kSectors;
  const float* rowEl =
      im.sectorElevation.data() + static_cast<std::size_t>(std::max(0, bin) / binsPerSector) * used;
  std::size_t j = static_cast<std::size_t>(std::lower_bound(rowEl, rowEl + used, el) - rowEl);
  if (j == used || (j > 0 && el - rowEl[j - 1] < rowEl[j] - el)) --j;
  // A pixel's return lies within a few hundredths of a degree of its row's sector mean.
  if (std::abs(el - rowEl[j]) > slack) return std::nullopt;
  const std::size_t px = static_cast<std::size_t>(im.byElevation[j].second) *
                             static_cast<std::size_t>(bins_) +
                         static_cast<std::size_t>(std::max(0, bin));
  if (im.range[px] == 0) return std::nullopt;
  const float centre = (static_cast<float>(bin) + 0.5f) / perRadian - static_cast<float>(M_PI);
  const float dEl = el - kElevationUnit * static_cast<float>(im.elevation[px]);
  const float dAz = (az - centre) * (horizontal / r);
  Beam b;
  b.range = kRangeUnit * static_cast<float>(im.range[px]);
  b.distance = r;
  b.lateral = r * std::sqrt(dEl * dEl + dAz * dAz);
  b.direction = (x - im.origin) / r;
  return b;
}

}  // namespace traverse::filters
