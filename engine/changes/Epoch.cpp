#include "changes/Epoch.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/Trajectory.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::changes {
namespace fs = std::filesystem;

namespace {

struct Keyframe {
  Eigen::Vector3d position;
  std::size_t firstSweep = 0, lastSweep = 0;
  bool hasSweeps = false;
};

Result<std::map<std::uint32_t, Keyframe>> readPoseTree(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error::io(path + ": cannot be read");
  std::map<std::uint32_t, Keyframe> out;
  try {
    const auto j = nlohmann::json::parse(in);
    for (const auto& k : j.at("keyframes")) {
      const auto& p = k.at("position");
      Keyframe f;
      f.position = {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
      if (k.contains("sweeps")) {
        f.firstSweep = k["sweeps"].at("first").get<std::size_t>();
        f.lastSweep = k["sweeps"].at("last").get<std::size_t>();
        f.hasSweeps = f.lastSweep >= f.firstSweep;
      }
      out[k.at("id").get<std::uint32_t>()] = f;
    }
  } catch (const std::exception&) {
    return Error::format(path + ": is not a pose tree (keyframes with id and position)");
  }
  if (out.empty()) return Error::format(path + ": has no keyframes");
  return out;
}

// A keyframe's viewpoint: the mean sensor position over its sweeps when the trajectory is
// there and covers them, else its first pose.
Eigen::Vector3d viewpointOf(const Keyframe& k, const Trajectory* trajectory) {
  if (!trajectory || !k.hasSweeps || k.lastSweep >= trajectory->size()) return k.position;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t s = k.firstSweep; s <= k.lastSweep; ++s) sum += (*trajectory)[s].translation;
  return sum / static_cast<double>(k.lastSweep - k.firstSweep + 1);
}

}  // namespace

Result<Epoch> makeEpoch(PointCloud cloud, std::vector<Eigen::Vector3f> viewpoint,
                        const std::string& source) {
  if (cloud.empty()) return Error::invalid(source + ": holds no points to compare");
  if (viewpoint.size() != cloud.size()) {
    return Error::invalid(source + ": needs one viewpoint per point");
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.positions[i].allFinite() || !viewpoint[i].allFinite()) {
      return Error::format(source + ": point " + std::to_string(i) +
                           " or its viewpoint is not a finite number");
    }
  }
  Epoch e;
  e.source = source;
  e.cloud = std::move(cloud);
  e.viewpoint = std::move(viewpoint);
  return e;
}

Result<Epoch> loadEpoch(const std::string& path, const Progress& progress) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error::io(path + ": does not exist");
  std::string cloudPath = path;
  fs::path dir = fs::path(path).parent_path();
  if (fs::is_directory(path, ec)) {
    dir = path;
    auto slamCloud = cloudPathOf(path);
    if (!slamCloud || !fs::exists(dir / "posetree.json", ec)) {
      return Error::invalid(path + ": is no SLAM result (needs cloud.ply and posetree.json)");
    }
    cloudPath = *slamCloud;
  }
  const std::string treePath = (dir / "posetree.json").string();
  if (!fs::exists(treePath, ec)) {
    return Error::invalid(path + ": has no posetree.json beside it to know where its points were "
                          "measured from");
  }
  auto cloud = readCloudFile(cloudPath, progress);
  if (!cloud) return cloud.error();
  if (cloud->empty()) return Error::invalid(cloudPath + ": holds no points to compare");
  if (!cloud->has(kPoseId)) {
    return Error::format(cloudPath + ": has no pose_id field to find its viewpoints by");
  }
  auto tree = readPoseTree(treePath);
  if (!tree) return tree.error();
  Trajectory trajectory;
  bool haveTrajectory = false;
  if (fs::exists(dir / "trajectory.tum", ec)) {
    auto t = readTum((dir / "trajectory.tum").string());
    if (!t) return t.error();
    trajectory = std::move(*t);
    haveTrajectory = true;
  }
  std::map<std::uint32_t, Eigen::Vector3f> view;
  for (const auto& [id, k] : *tree) {
    view[id] = (viewpointOf(k, haveTrajectory ? &trajectory : nullptr) - cloud->origin)
                   .cast<float>();
  }
  std::vector<Eigen::Vector3f> viewpoint(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto it = view.find(cloud->poseId[i]);
    if (it == view.end()) {
      return Error::format(treePath + ": has no pose " + std::to_string(cloud->poseId[i]) +
                           " of the cloud");
    }
    viewpoint[i] = it->second;
  }
  return makeEpoch(std::move(*cloud), std::move(viewpoint), path);
}

}  // namespace traverse::changes
