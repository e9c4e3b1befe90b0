// deviations.csv and deviations.json (Deviations.hpp).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asbuilt/Deviations.hpp"

namespace traverse::asbuilt {
namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A number for CSV (empty for NaN, 0.1 mm resolution) or JSON (null for NaN).
std::string csvNumber(double v) {
  if (!std::isfinite(v)) return {};
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << v;
  return out.str();
}

nlohmann::json jsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json vector3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

PointCloud deviationCloud(const PointCloud& survey, const DeviationResult& r,
                          const DeviationSettings& s) {
  PointCloud out = survey;
  out.setFields(survey.fields() | kScalar | kPlaneId | kColor);
  out.scalar = r.distance;
  out.scalarName = "distance";
  for (std::size_t i = 0; i < out.size(); ++i) {
    out.planeId[i] = r.element[i];
    if (r.element[i] < 0) {
      out.color[i] = {128, 128, 128};
      continue;
    }
    const double t = std::clamp(double(r.distance[i]) / (2 * s.threshold), -1.0, 1.0);
    const auto fade = static_cast<std::uint8_t>(std::lround(255 * (1 - std::abs(t))));
    out.color[i] = t >= 0 ? Rgb{255, fade, fade} : Rgb{fade, fade, 255};
  }
  return out;
}

std::string deviationsCsv(const DeviationResult& r) {
  std::ostringstream out;
  out << "element,name,points,offset_points,normal_x,normal_y,normal_z,mean_offset_m,"
         "median_offset_m,rms_m,mean_distance_m,off,sentence\n";
  for (std::size_t k = 0; k < r.elements.size(); ++k) {
    const auto& e = r.elements[k];
    out << k << ',' << quoted(e.name) << ',' << e.points << ',' << e.offsetPoints << ','
        << csvNumber(e.normal.x()) << ',' << csvNumber(e.normal.y()) << ','
        << csvNumber(e.normal.z()) << ',' << csvNumber(e.meanOffset) << ','
        << csvNumber(e.medianOffset) << ',' << csvNumber(e.rms) << ',' << csvNumber(e.meanDistance)
        << ',' << (e.off ? "yes" : "no") << ',' << quoted(e.sentence) << '\n';
  }
  return out.str();
}

std::string deviationsJson(const DeviationResult& r, const DeviationSettings& s,
                           const std::string& survey, const std::string& design) {
  using nlohmann::json;
  json elements = json::array();
  json sentences = json::array();
  for (std::size_t k = 0; k < r.elements.size(); ++k) {
    const auto& e = r.elements[k];
    elements.push_back({{"element", k},
                        {"name", e.name},
                        {"points", e.points},
                        {"offsetPoints", e.offsetPoints},
                        {"normal", vector3(e.normal)},
                        {"meanOffset", jsonNumber(e.meanOffset)},
                        {"medianOffset", jsonNumber(e.medianOffset)},
                        {"rms", jsonNumber(e.rms)},
                        {"meanDistance", jsonNumber(e.meanDistance)},
                        {"off", e.off}});
    if (e.off) sentences.push_back(e.sentence);
  }
  json registration;  // null without --register
  if (r.registration) {
    const Eigen::Matrix4d T = r.registration->T_a_b.matrix();
    json rows = json::array();
    for (int i = 0; i < 4; ++i) rows.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
    registration = {{"T_design_survey", rows},
                    {"rmse", r.registration->rmse},
                    {"overlap", r.registration->overlap},
                    {"iterations", r.registration->iterations},
                    {"converged", r.registration->converged},
                    {"coarse", r.registration->coarse}};
  }
  const json j = {{"survey", survey},
                  {"design", design},
                  {"units", "m"},
                  {"maxDistance", s.maxDistance},
                  {"threshold", s.threshold},
                  {"points", r.distance.size()},
                  {"beyond", r.beyond},
                  {"registration", registration},
                  {"elements", elements},
                  {"off", sentences},
                  {"warnings", r.warnings}};
  return j.dump(1) + "\n";
}

}  // namespace traverse::asbuilt
