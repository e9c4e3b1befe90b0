// changes.json and changes.ply's colours.
#include <nlohmann/json.hpp>

#include "changes/Changes.hpp"
#include "changes/ChangesFile.hpp"

namespace traverse::changes {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json box(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  return {{"min", vec(min)}, {"max", vec(max)}};
}

const Rgb kGrey{150, 150, 150}, kRed{220, 30, 30}, kGreen{30, 200, 40}, kBlue{40, 90, 230},
    kYellow{235, 200, 30};

Rgb colourOf(ChangeClass c) {
  switch (c) {
    case ChangeClass::Added: return kGreen;
    case ChangeClass::Removed: return kRed;
    case ChangeClass::Moved: return kBlue;
    case ChangeClass::Unobserved: return kYellow;
  }
  return kGrey;
}

}  // namespace

std::string changesJson(const ChangeResult& r, const ChangeSettings& s) {
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& c : r.changes) {
    nlohmann::json j = {{"class", changeClassName(c.changeClass)},
                        {"box", box(c.min, c.max)},
                        {"points", c.points},
                        {"volume", c.volume},
                        {"cellVolume", c.cellVolume}};
    if (c.changeClass == ChangeClass::Moved) j["from"] = box(c.fromMin, c.fromMax);
    changes.push_back(j);
  }
  nlohmann::json T = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    T.push_back({r.registration.T_a_b(i, 0), r.registration.T_a_b(i, 1), r.registration.T_a_b(i, 2),
                 r.registration.T_a_b(i, 3)});
  }
  const nlohmann::json j = {
      {"frame", "epoch A's world frame, metres; T_a_b maps B into it"},
      {"voxel", s.voxel},
      {"levelOfDetection", r.levelOfDetection},
      {"minVolume", s.minVolume},
      {"volume", "box volume of the change's points, each side at least one voxel; cellVolume: occupied cells"},
      {"registration", {{"rmse", r.registration.rmse}, {"fitness", r.registration.fitness}, {"T_a_b", T}}},
      {"changes", changes}};
  return j.dump(1) + "\n";
}

PointCloud changesCloud(const Epoch& a, const Epoch& b, const ChangeResult& r) {
  PointCloud out;
  out.origin = a.cloud.origin;
  out.setFields(kColor);
  out.reserve(a.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) {
    out.positions.push_back(a.cloud.positions[i]);
    const int c = i < r.changeOfA.size() ? r.changeOfA[i] : -1;
    out.color.push_back(c < 0 ? kGrey : colourOf(r.changes[c].changeClass));
  }
  const Eigen::Isometry3d T =
      Eigen::Translation3d(-a.cloud.origin) * r.registration.T_a_b * Eigen::Translation3d(b.cloud.origin);
  for (std::size_t i = 0; i < b.cloud.size() && i < r.changeOfB.size(); ++i) {
    if (r.changeOfB[i] < 0) continue;
    out.positions.push_back((T * b.cloud.positions[i].cast<double>()).cast<float>());
    out.color.push_back(colourOf(r.changes[r.changeOfB[i]].changeClass));
  }
  return out;
}

}  // namespace traverse::changes

namespace traverse::changes {
namespace {

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

}  // namespace

Result<ChangeClass> parseChangeClass(const std::string& name) {
  for (auto c : {ChangeClass::Added, ChangeClass::Removed, ChangeClass::Moved,
                 ChangeClass::Unobserved}) {
    if (name == changeClassName(c)) return c;
  }
  return Error::invalid("changes.json: unknown change class '" + name +
                        "' (added, removed, moved or unobserved)");
}

Result<ChangesFile> readChangesJson(const std::string& text) {
  ChangesFile file;
  try {
    const auto j = nlohmann::json::parse(text);
    if (!j.is_object() || !j.contains("changes") || !j["changes"].is_array()) {
      return Error::invalid("changes.json: no \"changes\" list; is this a changes.json?");
    }
    file.voxel = j.value("voxel", 0.0);
    file.levelOfDetection = j.value("levelOfDetection", 0.0);
    if (j.contains("registration")) {
      const auto& r = j["registration"];
      file.registration.rmse = r.value("rmse", 0.0);
      file.registration.fitness = r.value("fitness", 0.0);
      if (r.contains("T_a_b")) {
        for (int i = 0; i < 4; ++i) {
          for (int k = 0; k < 4; ++k) file.registration.T_a_b(i, k) = r["T_a_b"].at(i).at(k).get<double>();
        }
      }
    }
    for (const auto& c : j["changes"]) {
      Change change;
      auto cls = parseChangeClass(c.at("class").get<std::string>());
      if (!cls) return cls.error();
      change.changeClass = *cls;
      change.min = vec3(c.at("box").at("min"));
      change.max = vec3(c.at("box").at("max"));
      if (c.contains("from")) {
        change.fromMin = vec3(c["from"].at("min"));
        change.fromMax = vec3(c["from"].at("max"));
      }
      change.points = c.value("points", std::size_t{0});
      change.volume = c.value("volume", 0.0);
      change.cellVolume = c.value("cellVolume", 0.0);
      file.changes.push_back(change);
    }
  } catch (const nlohmann::json::exception& e) {
    return Error::invalid(std::string("changes.json: ") + e.what());
  }
  return file;
}

}  // namespace traverse::changes
