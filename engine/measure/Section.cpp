#include "measure/Section.hpp"

#include <cmath>
#include <string>

namespace traverse::measure {
namespace {

constexpr std::size_t kProgressStride = 1 << 20;

bool reportAndCheck(std::size_t i, std::size_t n, const Progress& progress) {
  if (i % kProgressStride != 0) return true;
  progress.report(n == 0 ? 1.0 : static_cast<double>(i) / static_cast<double>(n), "section");
  return !progress.cancelled();
}

void keep(Section& section, const PointCloud& cloud, std::size_t i, const Eigen::Vector2d& uv) {
  section.points.push_back(uv);
  section.sourceIndex.push_back(i);
  section.cloud.pushFrom(cloud, i);
}

}  // namespace

Status HorizontalSectionSettings::validate() const {
  if (!std::isfinite(z)) return Error::invalid("the section height z must be a finite number");
  if (!(dz > 0) || !std::isfinite(dz)) {
    return Error::invalid("the section half thickness dz must be > 0, not " + std::to_string(dz));
  }
  return {};
}

Status VerticalSectionSettings::validate() const {
  if (polyline.size() < 2) return Error::invalid("a vertical section needs a line of 2+ points");
  for (const auto& p : polyline) {
    if (!p.allFinite()) return Error::invalid("the section line has a non-finite coordinate");
  }
  if (!(polylineLength2d(polyline) > 1e-6)) {
    return Error::invalid("the section line has zero length");
  }
  if (!(halfWidth > 0) || !std::isfinite(halfWidth)) {
    return Error::invalid("the section half width must be > 0");
  }
  return {};
}

double polylineLength2d(const std::vector<Eigen::Vector2d>& polyline) {
  double length = 0;
  for (std::size_t i = 1; i < polyline.size(); ++i) length += (polyline[i] - polyline[i - 1]).norm();
  return length;
}

Eigen::Vector3d Section::toWorld(const Eigen::Vector2d& uv) const {
  if (kind == SectionKind::Horizontal) return {uv.x(), uv.y(), z};
  double start = 0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const Eigen::Vector2d d = polyline[i] - polyline[i - 1];
    const double len = d.norm();
    if (uv.x() <= start + len || i + 1 == polyline.size()) {
      const Eigen::Vector2d xy = polyline[i - 1] + d / std::max(len, 1e-12) * (uv.x() - start);
      return {xy.x(), xy.y(), uv.y()};
    }
    start += len;
  }
  return {uv.x(), 0.0, uv.y()};
}

Result<Section> horizontalSection(const PointCloud& cloud, const HorizontalSectionSettings& s,
                                  const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  Section section;
  section.kind = SectionKind::Horizontal;
  section.z = s.z;
  section.dz = s.dz;
  section.cloud.origin = cloud.origin;
  // Compare in the cloud's local frame so the test costs one float subtraction per point.
  const double lo = s.z - s.dz - cloud.origin.z(), hi = s.z + s.dz - cloud.origin.z();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!reportAndCheck(i, cloud.size(), progress)) return Error::cancelled();
    const Eigen::Vector3f& p = cloud.positions[i];
    if (p.z() < lo || p.z() > hi) continue;
    keep(section, cloud, i, cloud.world(i).head<2>());
  }
  progress.report(1.0, "section");
  return section;
}

Result<Section> verticalSection(const PointCloud& cloud, const VerticalSectionSettings& s,
                                const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  Section section;
  section.kind = SectionKind::Vertical;
  section.polyline = s.polyline;
  section.halfWidth = s.halfWidth;
  section.cloud.origin = cloud.origin;
  struct Seg {
    Eigen::Vector2d a, dir;
    double length, start;
    std::size_t index;  // in the polyline
  };
  std::vector<Seg> segs;
  double start = 0;
  for (std::size_t i = 1; i < s.polyline.size(); ++i) {
    const Eigen::Vector2d d = s.polyline[i] - s.polyline[i - 1];
    const double len = d.norm();
    if (len > 1e-9) segs.push_back({s.polyline[i - 1], d / len, len, start, i - 1});
    start += len;
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!reportAndCheck(i, cloud.size(), progress)) return Error::cancelled();
    const Eigen::Vector3d w = cloud.world(i);
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const Eigen::Vector2d rel = w.head<2>() - segs[k].a;
      const double t = rel.dot(segs[k].dir);
      const double off = std::abs(segs[k].dir.x() * rel.y() - segs[k].dir.y() * rel.x());
      if (t < 0 || t > segs[k].length || off > s.halfWidth) continue;
      keep(section, cloud, i, {segs[k].start + t, w.z()});
      section.segment.push_back(segs[k].index);
      break;
    }
  }
  progress.report(1.0, "section");
  return section;
}

}  // namespace traverse::measure
