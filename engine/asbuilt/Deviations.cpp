#include "asbuilt/Deviations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "asbuilt/DesignIndex.hpp"
#include "compare/CompareJson.hpp"
#include "compare/Distances.hpp"
#include "core/Parallel.hpp"

namespace traverse::asbuilt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSameDirection = 0.985;  // cos 10 deg: triangles of one face direction
constexpr double kAlongNormal = 0.866;    // cos 30 deg: a face measuring the offset along N
constexpr std::size_t kBlock = 1 << 16;   // points measured between progress reports

// Flipped so that its largest component is positive (a direction up to sign, made unique).
Eigen::Vector3d canonical(const Eigen::Vector3d& n) {
  int k = 0;
  n.cwiseAbs().maxCoeff(&k);
  return n[k] < 0 ? Eigen::Vector3d(-n) : n;
}

// The direction (up to sign) of the largest share of the element's triangle area.
Eigen::Vector3d designNormal(const mesh::TriangleMesh& m) {
  struct Cluster {
    Eigen::Vector3d sum;
    double area;
  };
  std::vector<Cluster> clusters;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const Eigen::Vector3d c = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    if (mesh::isDegenerate(c)) continue;
    const double area = c.norm() / 2;
    const Eigen::Vector3d n = canonical(c.normalized());
    auto it = std::find_if(clusters.begin(), clusters.end(), [&](const Cluster& k) {
      return std::abs(k.sum.normalized().dot(n)) > kSameDirection;
    });
    if (it == clusters.end()) {
      clusters.push_back({n * area, area});
    } else {
      it->sum += (it->sum.dot(n) < 0 ? -area : area) * n;
      it->area += area;
    }
  }
  if (clusters.empty()) return Eigen::Vector3d::UnitZ();
  const auto best =
      std::max_element(clusters.begin(), clusters.end(),
                       [](const Cluster& a, const Cluster& b) { return a.area < b.area; });
  return canonical(best->sum.normalized());
}

// Reorders v.
double median(std::vector<float>& v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return (double(*mid) + double(*std::max_element(v.begin(), mid))) / 2;
}

// "+y" for an axis, "(0.71, 0.71, 0.00)" otherwise.
std::string directionText(const Eigen::Vector3d& d) {
  static const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) > 0.99) return std::string(d[k] > 0 ? "+" : "-") + axes[k];
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", d.x(), d.y(), d.z());
  return buf;
}

void judge(ElementDeviation& e, const DeviationSettings& s) {
  e.off = e.offsetPoints >= s.minPoints && std::abs(e.medianOffset) > s.threshold;
  if (!e.off) return;
  char cm[32];
  std::snprintf(cm, sizeof cm, "%.1f", std::abs(e.medianOffset) * 100);
  e.sentence = e.name + " is " + cm + " cm off its design face (towards " +
               directionText(e.medianOffset > 0 ? e.normal : Eigen::Vector3d(-e.normal)) + ")";
}

// Every element's figures from its points' distances and offsets (NaN: not on a face along
// +-N); r.elements[e].normal already set.
void summarise(const std::vector<mesh::TriangleMesh>& design, const std::vector<float>& offset,
               const DeviationSettings& s, DeviationResult& r) {
  const std::size_t n = design.size();
  struct Sums {
    double sum = 0, sq = 0, off = 0;
    std::size_t points = 0;
  };
  std::vector<Sums> sums(n);
  std::vector<std::vector<float>> offsets(n);  // for the median
  for (std::size_t i = 0; i < offset.size(); ++i) {
    if (r.element[i] < 0) continue;
    const auto e = static_cast<std::size_t>(r.element[i]);
    const double d = r.distance[i];
    sums[e].sum += d, sums[e].sq += d * d, ++sums[e].points;
    if (!std::isnan(offset[i])) {
      sums[e].off += offset[i];
      offsets[e].push_back(offset[i]);
    }
  }
  for (std::size_t e = 0; e < n; ++e) {
    ElementDeviation& d = r.elements[e];
    d.name = design[e].name.empty() ? "element " + std::to_string(e + 1) : design[e].name;
    d.points = sums[e].points;
    d.offsetPoints = offsets[e].size();
    d.meanDistance = d.points ? sums[e].sum / double(d.points) : kNaN;
    d.rms = d.points ? std::sqrt(sums[e].sq / double(d.points)) : kNaN;
    d.meanOffset = d.offsetPoints ? sums[e].off / double(d.offsetPoints) : kNaN;
    d.medianOffset = median(offsets[e]);
    std::vector<float>().swap(offsets[e]);  // freed as soon as used
    judge(d, s);
  }
}

}  // namespace

Status DeviationSettings::validate() const {
  if (!(maxDistance > 0)) return Error::invalid("the largest distance to the design must be > 0 m");
  if (!(threshold > 0)) return Error::invalid("the off-design threshold must be > 0 m");
  if (!(sampleSpacing > 0)) return Error::invalid("the design's sample spacing must be > 0 m");
  if (threads < 1) return Error::invalid("threads must be 1 or more");
  return registration.validate();
}

PointCloud sampleDesign(const std::vector<mesh::TriangleMesh>& design, double spacing) {
  PointCloud out;
  out.setFields(kNormal);
  for (const auto& m : design) {
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices[t[0]];
      const Eigen::Vector3d u = m.vertices[t[1]] - a, v = m.vertices[t[2]] - a;
      const Eigen::Vector3d c = u.cross(v);
      if (mesh::isDegenerate(c)) continue;
      const Eigen::Vector3f n = c.normalized().cast<float>();
      const int nu = std::max(1, static_cast<int>(std::ceil(u.norm() / spacing)));
      const int nv = std::max(1, static_cast<int>(std::ceil(v.norm() / spacing)));
      std::size_t placed = 0;
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          const double x = (i + 0.5) / nu, y = (j + 0.5) / nv;
          if (x + y > 1.0) continue;
          out.positions.push_back((a + u * x + v * y).cast<float>());
          out.normal.push_back(n);
          ++placed;
        }
      }
      if (placed == 0) {
        out.positions.push_back((a + (u + v) / 3).cast<float>());
        out.normal.push_back(n);
      }
    }
  }
  return out;
}

Result<DeviationResult> compareToDesign(PointCloud& survey,
                                        const std::vector<mesh::TriangleMesh>& design,
                                        const DeviationSettings& settings,
                                        const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  TRAVERSE_TRY(compare::checkCloud(survey, "the survey"));
  auto index = DesignIndex::create(design);
  if (!index) return index.error();
  DeviationResult r;
  if (settings.registerSurvey) {
    const PointCloud samples = sampleDesign(design, settings.sampleSpacing);
    compare::RegistrationSettings rs = settings.registration;
    rs.icpWhenNoCoarse = true;
    auto reg = settings.coarse
                   ? compare::registerClouds(samples, survey, rs, progress.child(0.0, 0.5))
                   : compare::registerClouds(samples, survey, Eigen::Isometry3d::Identity(), rs,
                                             progress.child(0.2, 0.5));
    if (!reg) return reg.error();
    if (!reg->warning.empty())
      r.warnings.push_back(reg->warning + ": ICP from the survey as it lies");
    compare::moveCloud(survey, reg->T_a_b);
    r.registration = *reg;
  }
  r.elements.resize(design.size());
  for (std::size_t e = 0; e < design.size(); ++e) r.elements[e].normal = designNormal(design[e]);
  const Progress measuring = progress.child(settings.registerSurvey ? 0.5 : 0.0, 1.0);
  // Per point: its signed distance, element and offset along the element's N (NaN when its
  // face is not within 30 degrees of +-N), each worker writing its own slots.
  r.distance.resize(survey.size());
  r.element.resize(survey.size());
  std::vector<float> offset(survey.size());
  const DesignIndex& tree = **index;
  const auto measure = [&](std::size_t i) {
    const NearestFace f = tree.nearest(survey.world(i));
    if (!(std::abs(f.distance) <= settings.maxDistance)) {
      r.distance[i] = std::nanf("");
      r.element[i] = -1;
      offset[i] = std::nanf("");
      return;
    }
    r.distance[i] = static_cast<float>(f.distance);
    r.element[i] = f.element;
    const double along = f.normal.dot(r.elements[static_cast<std::size_t>(f.element)].normal);
    offset[i] = std::abs(along) > kAlongNormal
                    ? static_cast<float>(along > 0 ? f.distance : -f.distance)
                    : std::nanf("");
  };
  for (std::size_t begin = 0; begin < survey.size(); begin += kBlock) {
    if (measuring.cancelled()) return Error::cancelled();
    const std::size_t end = std::min(survey.size(), begin + kBlock);
    parallelFor(
        end - begin, [&](std::size_t k) { measure(begin + k); }, settings.threads);
    measuring.report(double(end) / double(survey.size()), "measuring against the design");
  }
  r.beyond = static_cast<std::size_t>(std::count(r.element.begin(), r.element.end(), -1));
  summarise(design, offset, settings, r);
  return r;
}

}  // namespace traverse::asbuilt
