#include "slam/SlamConfig.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace traverse::slam {
namespace {

using nlohmann::json;

// Every scalar field once, so JSON reading, writing and validation cannot drift apart.
template <class C, class F>
void visitFields(C& c, F&& f) {
  f("processName", c.processName);
  f("bagPath", c.bagPath);
  f("rigPath", c.rigPath);
  f("profile", c.profile);
  f("topic", c.topic);
  f("useImu", c.useImu);
  f("imuTopic", c.imuTopic);
  f("skipFirstInterval", c.skipFirstInterval);
  f("fixedInterval", c.fixedInterval);
  f("lossDetection", c.lossDetection);
  f("minRange", c.minRange);
  f("maxRange", c.maxRange);
  f("coarseStride", c.coarseStride);
  f("curvatureHalfWindow", c.curvatureHalfWindow);
  f("planarCurvature", c.planarCurvature);
  f("angularCurvature", c.angularCurvature);
  f("planarNeighbours", c.planarNeighbours);
  f("featuresPerSector", c.featuresPerSector);
  f("normalRadius", c.normalRadius);
  f("coarseMapVoxel", c.coarseMapVoxel);
  f("coarseMaxCorrespondence", c.coarseMaxCorrespondence);
  f("coarseIterations", c.coarseIterations);
  f("denseVoxel", c.denseVoxel);
  f("refineVoxel", c.refineVoxel);
  f("mapVoxel", c.mapVoxel);
  f("mapPointsPerVoxel", c.mapPointsPerVoxel);
  f("mapRadius", c.mapRadius);
  f("refineWindow", c.refineWindow);
  f("refineMaxCorrespondence", c.refineMaxCorrespondence);
  f("refineIterations", c.refineIterations);
  f("robustKernel", c.robustKernel);
  f("maxVerticalJump", c.maxVerticalJump);
  f("maxSpeed", c.maxSpeed);
  f("maxAcceleration", c.maxAcceleration);
  f("maxAngularSpeed", c.maxAngularSpeed);
  f("maxGap", c.maxGap);
  f("minConstraint", c.minConstraint);
  f("minFitness", c.minFitness);
  f("recoveryMaxCorrespondence", c.recoveryMaxCorrespondence);
  f("recoveryBufferSweeps", c.recoveryBufferSweeps);
  f("recoveryMaxRange", c.recoveryMaxRange);
  f("recoverySorNeighbours", c.recoverySorNeighbours);
  f("recoverySorStdDev", c.recoverySorStdDev);
  f("recoveryMlsRadius", c.recoveryMlsRadius);
  f("levelMap", c.levelMap);
  f("cloudVoxel", c.cloudVoxel);
  f("removeReflections", c.removeReflections);
  f("reflectionTolerance", c.reflectionTolerance);
  f("keyframeDistance", c.keyframeDistance);
  f("keyframeAngleDeg", c.keyframeAngleDeg);
}

bool readValue(const json& j, std::string& v) {
  if (!j.is_string()) return false;
  v = j.get<std::string>();
  return true;
}
bool readValue(const json& j, bool& v) {
  if (!j.is_boolean()) return false;
  v = j.get<bool>();
  return true;
}
bool readValue(const json& j, double& v) {
  if (!j.is_number()) return false;
  v = j.get<double>();
  return true;
}
bool readValue(const json& j, int& v) {
  if (!j.is_number_integer()) return false;
  v = j.get<int>();
  return true;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

Status SlamConfig::validate() const {
  auto bad = [](const std::string& m) -> Status { return Error::invalid(m); };
  std::string problem;
  // Every numeric parameter must be finite and positive except the few allowed to be 0.
  visitFields(*this, [&](const char* name, const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
      const double x = static_cast<double>(v);
      const bool zeroOk = std::string(name) == "fixedInterval";
      if (problem.empty() && (!std::isfinite(x) || x < 0 || (x == 0 && !zeroOk))) {
        problem = std::string("SLAM parameter ") + name + " must be " +
                  (zeroOk ? "0 or more" : "more than 0") + ", not " + number(x);
      }
    }
  });
  if (!problem.empty()) return bad(problem);
  if (profile != "backpack-vlp16" && profile != "rover-2d" && profile != "static-pantilt") {
    return bad("unknown rig profile '" + profile +
               "' (known: backpack-vlp16, rover-2d, static-pantilt)");
  }
  if (minRange >= maxRange) {
    return bad("minRange " + number(minRange) + " m must be below maxRange " +
               number(maxRange) + " m");
  }
  if (minFitness > 1) return bad("minFitness must be at most 1, not " + number(minFitness));
  for (const auto& i : intervals) {
    if (!(i.from >= 0) || !(i.to > i.from) || !std::isfinite(i.to)) {
      return bad("interval " + number(i.from) + ":" + number(i.to) +
                 " must satisfy 0 <= FROM < TO (seconds from the recording start)");
    }
  }
  for (std::size_t i = 1; i < intervals.size(); ++i) {
    if (intervals[i].from < intervals[i - 1].to) {
      return bad("interval " + number(intervals[i].from) + ":" + number(intervals[i].to) +
                 " overlaps or precedes the one before it; list intervals in time order");
    }
  }
  return {};
}

std::string toJson(const SlamConfig& config) {
  json j = json::object();
  visitFields(config, [&](const char* name, const auto& v) { j[name] = v; });
  json list = json::array();
  for (const auto& i : config.intervals) list.push_back({{"from", i.from}, {"to", i.to}});
  j["intervals"] = list;
  return j.dump(2);
}

Result<SlamConfig> slamConfigFromJson(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return Error::format("SLAM configuration is not a JSON object");
  }
  if (auto p = j.find("parameters"); p != j.end() && p->is_object()) {
    const json inner = *p;  // a whole report.json: read the run's parameters
    j = inner;
  }
  SlamConfig c;
  std::string problem;
  std::size_t known = 0;
  visitFields(c, [&](const char* name, auto& v) {
    auto it = j.find(name);
    if (it == j.end()) return;
    ++known;
    if (!readValue(*it, v) && problem.empty()) {
      problem = std::string("SLAM configuration key '") + name + "' has the wrong type";
    }
  });
  if (!problem.empty()) return Error::format(problem);
  if (auto it = j.find("intervals"); it != j.end()) {
    ++known;
    if (!it->is_array()) return Error::format("SLAM configuration 'intervals' is not a list");
    for (const auto& e : *it) {
      SlamInterval i;
      if (!e.is_object() || !e.contains("from") || !e.contains("to") ||
          !readValue(e["from"], i.from) || !readValue(e["to"], i.to)) {
        return Error::format("SLAM configuration interval needs numbers 'from' and 'to'");
      }
      c.intervals.push_back(i);
    }
  }
  if (known != j.size()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool found = it.key() == "intervals";
      visitFields(c, [&](const char* name, const auto&) { found |= it.key() == name; });
      if (!found) return Error::format("SLAM configuration has unknown key '" + it.key() + "'");
    }
  }
  return c;
}

Result<SlamInterval> parseInterval(const std::string& text) {
  const auto colon = text.find(':');
  SlamInterval i;
  if (colon != std::string::npos) {
    std::istringstream a(text.substr(0, colon)), b(text.substr(colon + 1));
    if ((a >> i.from) && a.eof() && (b >> i.to) && b.eof() && i.from >= 0 && i.to > i.from) {
      return i;
    }
  }
  return Error::invalid("interval '" + text +
                        "' must be FROM:TO in seconds from the recording start, FROM < TO");
}

}  // namespace traverse::slam
