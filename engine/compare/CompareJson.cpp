#include "compare/CompareJson.hpp"

#include <nlohmann/json.hpp>

namespace traverse::compare {
namespace {

nlohmann::json statsJson(const CompareReport& r) {
  const DistanceStats& s = r.stats;
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& b : s.histogram)
    hist.push_back({{"from", b.from}, {"to", b.to}, {"count", b.count}});
  return {
      {"model", distanceModelName(r.model)},
      {"points", s.count},
      {"beyond", r.beyond},
      {"model_fallbacks", r.modelFallbacks},
      {"mean", s.mean},
      {"std", s.std},
      {"median", s.median},
      {"rms", s.rms},
      {"min", s.min},
      {"max", s.max},
      {"mostPopulated", {{"distance", s.mostPopulated.distance}, {"count", s.mostPopulated.count}}},
      {"greatest", {{"distance", s.greatest.distance}, {"count", s.greatest.count}}},
      {"significant_count", s.significantCount},
      {"histogram", hist}};
}

nlohmann::json registrationJson(const Registration& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    rows.push_back({r.T_a_b(i, 0), r.T_a_b(i, 1), r.T_a_b(i, 2), r.T_a_b(i, 3)});
  }
  return {{"rmse", r.rmse},           {"T_a_b", rows},
          {"overlap", r.overlap},     {"iterations", r.iterations},
          {"converged", r.converged}, {"samples", r.samples},
          {"coarse", r.coarse}};
}

}  // namespace

std::string compareJson(const CompareReport& report) {
  nlohmann::json j;
  j["a"] = report.a;
  j["b"] = report.b;
  j["registration"] =
      report.registration ? registrationJson(*report.registration) : nlohmann::json(nullptr);
  j["distances"] = statsJson(report);
  return j.dump(1) + "\n";
}

void moveCloud(PointCloud& b, const Eigen::Isometry3d& T_a_b) {
  const Eigen::Matrix3f R = T_a_b.linear().cast<float>();
  for (auto& p : b.positions) p = R * p;
  for (auto& n : b.normal) n = R * n;
  b.origin = T_a_b * b.origin;
}

}  // namespace traverse::compare
