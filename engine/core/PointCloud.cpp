#include "core/PointCloud.hpp"

#include <algorithm>

namespace traverse {
namespace {

template <class F>
void forEachField(PointCloud& c, F&& f) {
  f(kIntensity, c.intensity);
  f(kRing, c.ring);
  f(kTime, c.time);
  f(kPoseId, c.poseId);
  f(kLabel, c.label);
  f(kPlaneId, c.planeId);
  f(kScalar, c.scalar);
  f(kColor, c.color);
}

template <class F>
void forEachField(const PointCloud& c, F&& f) {
  forEachField(const_cast<PointCloud&>(c), [&](CloudField bit, const auto& v) { f(bit, v); });
}

}  // namespace

std::uint32_t PointCloud::fields() const {
  std::uint32_t bits = 0;
  forEachField(*this, [&](CloudField bit, const auto& v) {
    if (!v.empty()) bits |= bit;
  });
  return bits;
}

void PointCloud::setFields(std::uint32_t fieldBits) {
  const std::size_t n = positions.size();
  forEachField(*this, [&](CloudField bit, auto& v) {
    if (fieldBits & bit) {
      v.resize(n);
    } else {
      v.clear();
      v.shrink_to_fit();
    }
  });
}

void PointCloud::reserve(std::size_t n) {
  positions.reserve(n);
  forEachField(*this, [&](CloudField, auto& v) {
    if (!v.empty()) v.reserve(n);
  });
}

void PointCloud::resize(std::size_t n) {
  const std::uint32_t present = fields();
  positions.resize(n, Eigen::Vector3f::Zero());
  forEachField(*this, [&](CloudField bit, auto& v) {
    if (present & bit) v.resize(n);
  });
}

void PointCloud::clear() {
  positions.clear();
  forEachField(*this, [&](CloudField, auto& v) { v.clear(); });
}

void PointCloud::append(const PointCloud& other) {
  const std::size_t before = size();
  const std::uint32_t mine = fields();
  const std::uint32_t theirs = other.fields();
  const Eigen::Vector3f shift = (other.origin - origin).cast<float>();
  positions.reserve(before + other.size());
  for (const auto& p : other.positions) positions.push_back(p + shift);
  forEachField(*this, [&](CloudField bit, auto& v) {
    using V = std::decay_t<decltype(v)>;
    const bool need = ((mine | theirs) & bit) != 0 && (before + other.size()) > 0;
    if (!need) return;
    v.resize(before);  // zero-fill when this cloud lacked the field
    const V* src = nullptr;
    forEachField(other, [&](CloudField b2, const auto& w) {
      if constexpr (std::is_same_v<std::decay_t<decltype(w)>, V>) {
        if (b2 == bit) src = &w;
      }
    });
    if (src && !src->empty()) {
      v.insert(v.end(), src->begin(), src->end());
    } else {
      v.resize(before + other.size());
    }
  });
  if (scalarName.empty()) scalarName = other.scalarName;
}

void PointCloud::pushFrom(const PointCloud& src, std::size_t i) {
  const std::size_t before = size();
  positions.push_back(src.positions[i] + (src.origin - origin).cast<float>());
  forEachField(*this, [&](CloudField bit, auto& v) {
    using V = std::decay_t<decltype(v)>;
    const bool mine = before == 0 || v.size() == before;
    if (!mine) return;
    bool copied = false;
    forEachField(src, [&](CloudField b2, const auto& w) {
      if constexpr (std::is_same_v<std::decay_t<decltype(w)>, V>) {
        if (b2 == bit && !w.empty()) {
          v.push_back(w[i]);
          copied = true;
        }
      }
    });
    if (!copied && before > 0) v.emplace_back();
  });
  if (scalarName.empty()) scalarName = src.scalarName;
}

PointCloud selectPoints(const PointCloud& src, const std::vector<std::uint32_t>& indices) {
  PointCloud out;
  out.origin = src.origin;
  out.scalarName = src.scalarName;
  out.positions.resize(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) out.positions[k] = src.positions[indices[k]];
  forEachField(src, [&](CloudField bit, const auto& from) {
    if (from.empty()) return;
    forEachField(out, [&](CloudField b2, auto& to) {
      if constexpr (std::is_same_v<std::decay_t<decltype(to)>, std::decay_t<decltype(from)>>) {
        if (b2 != bit) return;
        to.resize(indices.size());
        for (std::size_t k = 0; k < indices.size(); ++k) to[k] = from[indices[k]];
      }
    });
  });
  return out;
}

const char* cloudFieldName(CloudField field) {
  switch (field) {
    case kIntensity: return "intensity";
    case kRing: return "ring";
    case kTime: return "time";
    case kPoseId: return "poseId";
    case kLabel: return "label";
    case kPlaneId: return "planeId";
    case kScalar: return "scalar";
    case kColor: return "color";
  }
  return "unknown";
}

Status PointCloud::validate() const {
  const std::size_t n = positions.size();
  const char* bad = nullptr;
  forEachField(*this, [&](CloudField bit, const auto& v) {
    if (!bad && !v.empty() && v.size() != n) bad = cloudFieldName(bit);
  });
  if (bad) {
    return Error::invalid(std::string("point cloud field '") + bad +
                          "' has a different length than the positions");
  }
  return {};
}

Bounds PointCloud::bounds() const {
  Bounds b;
  if (positions.empty()) return b;
  Eigen::Vector3f lo = positions.front(), hi = positions.front();
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  b.min = origin + lo.cast<double>();
  b.max = origin + hi.cast<double>();
  return b;
}

}  // namespace traverse
