#include "segment/PlanesJson.hpp"

#include <nlohmann/json.hpp>

namespace traverse::segment {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

std::string planesJson(const PlaneResult& r, const Eigen::Vector3d& origin, std::size_t points,
                       const PlaneSettings& s) {
  nlohmann::json planes = nlohmann::json::array();
  for (const auto& p : r.planes) {
    nlohmann::json hull = nlohmann::json::array();
    for (const auto& q : p.hull) hull.push_back(vec(q + origin));
    planes.push_back({{"id", p.id},
                      {"class", planeClassName(p.planeClass)},
                      {"normal", vec(p.normal)},
                      {"d", p.d + p.normal.dot(origin)},
                      {"centroid", vec(p.centroid + origin)},
                      {"inliers", p.inliers},
                      {"rms", p.rms},
                      {"area", p.area},
                      {"width", p.width},
                      {"height", p.height},
                      {"hull", hull}});
  }
  nlohmann::json j = {{"points", points},      {"assigned", r.assigned}, {"threshold", s.threshold},
                      {"min_area", s.minArea}, {"hull_kind", "cells"},   {"planes", planes}};
  return j.dump(1) + "\n";
}

}  // namespace traverse::segment
