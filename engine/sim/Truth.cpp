#include "sim/Truth.hpp"

#include <nlohmann/json.hpp>

namespace traverse::sim {
namespace {

nlohmann::json array3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::vector<MeasuredDimension> measureTruth(const Scene& scene, const RayCaster& caster) {
  std::vector<MeasuredDimension> out;
  for (const auto& t : scene.truth) {
    MeasuredDimension m;
    m.truth = t;
    const Eigen::Vector3d origin(t.at.x(), t.at.y(), scene.floorZ + t.height);
    Ray forward{origin.cast<float>(), t.axis.cast<float>(), 1000.0f, 0.0f};
    Ray backward{origin.cast<float>(), (-t.axis).cast<float>(), 1000.0f, 0.0f};
    const Hit a = caster.cast(forward), b = caster.cast(backward);
    m.complete = a.hit() && b.hit();
    if (m.complete) {
      m.to = origin + t.axis * a.distance;
      m.from = origin - t.axis * b.distance;
      m.measured = (m.to - m.from).norm();
    }
    out.push_back(m);
  }
  return out;
}

std::string truthJson(const Scene& scene, const std::vector<MeasuredDimension>& dims) {
  nlohmann::json j;
  j["scene"] = scene.name;
  j["description"] = scene.description;
  j["source"] = scene.source;
  j["frame"] = "world: metres, z up; trajectory_gt.tum and gt_cloud.ply use the same frame";
  j["floorZ"] = scene.floorZ;
  j["ceilingHeight"] = scene.ceilingHeight;
  auto& list = j["dimensions"] = nlohmann::json::array();
  for (const auto& d : dims) {
    nlohmann::json e;
    e["name"] = d.truth.name;
    e["value"] = d.truth.value;
    e["measured"] = d.complete ? nlohmann::json(d.measured) : nlohmann::json();
    e["height"] = d.truth.height;
    e["axis"] = array3(d.truth.axis);
    if (d.complete) {
      e["from"] = array3(d.from);
      e["to"] = array3(d.to);
    }
    e["source"] = d.truth.source;
    list.push_back(e);
  }
  j["epoch"] = scene.epoch;
  j["epochs"] = scene.epochCount;
  auto& changes = j["changes"] = nlohmann::json::array();
  for (const auto& c : scene.changes) {
    if (c.epoch > scene.epoch) continue;
    const auto box = changeBox(scene, c);
    changes.push_back({{"name", c.name},
                       {"class", c.objectClass},
                       {"action", c.removes() ? "removed" : "added"},
                       {"epoch", c.epoch},
                       {"box", {{"min", array3(box.min())}, {"max", array3(box.max())}}}});
  }
  return j.dump(2) + "\n";
}

}  // namespace traverse::sim
