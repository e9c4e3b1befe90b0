#include "slam/internal/OutputFiles.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace traverse::slam::internal {
namespace {

using nlohmann::json;

json imagesJson(const std::vector<images::ImageChoice>& choices) {
  json out = json::object();
  for (const auto& c : choices) {
    json candidates = json::array();
    for (const auto& k : c.candidates) {
      candidates.push_back({{"stamp", k.stamp}, {"score", k.score}});
    }
    out[c.camera] = {{"topic", c.topic}, {"stamp", c.stamp}, {"file", c.file},
                     {"score", c.score}, {"candidates", candidates}};
  }
  return out;
}

}  // namespace

std::vector<SlamKeyframe> keyframesOf(const Trajectory& trajectory, const SlamConfig& c) {
  std::vector<SlamKeyframe> out;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const auto& p = trajectory[k];
    if (!out.empty()) {
      const auto& last = out.back().pose;
      const double d = (p.translation - last.translation).norm();
      const double a = p.rotation.angularDistance(last.rotation) * 180.0 / M_PI;
      if (d < c.keyframeDistance && a < c.keyframeAngleDeg) {
        out.back().lastSweep = k;
        continue;
      }
    }
    SlamKeyframe kf;
    kf.id = static_cast<std::uint32_t>(out.size());
    kf.pose = p;
    kf.firstSweep = kf.lastSweep = k;
    out.push_back(kf);
  }
  return out;
}

std::string poseTreeJson(const std::vector<SlamKeyframe>& keyframes, const PoseTreeFrame& frame) {
  json nodes = json::array();
  for (const auto& k : keyframes) {
    const auto& p = k.pose;
    nodes.push_back(
        {{"id", k.id},
         {"time", p.time},
         {"position", {p.translation.x(), p.translation.y(), p.translation.z()}},
         {"rotation", {p.rotation.x(), p.rotation.y(), p.rotation.z(), p.rotation.w()}},
         {"sweeps", {{"first", k.firstSweep}, {"last", k.lastSweep}}},
         {"points", {{"first", k.firstPoint}, {"count", k.pointCount}}},
         {"images", imagesJson(k.images)}});
  }
  return json{{"frame", frame.frame},
              {"cloud", "cloud.ply"},
              {"pose", frame.pose + ", quaternion x y z w"},
              {"topic", frame.topic},
              {"keyframes", nodes}}
      .dump(1);
}

Status writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text << '\n';
  if (!out) return Error::io(path + ": cannot be written");
  return {};
}

}  // namespace traverse::slam::internal
