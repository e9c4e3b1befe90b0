#include "TestData.hpp"
#include "MeasureFixture.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "io/cloud/CloudFile.hpp"
#include "sim/Simulator.hpp"

namespace traverse::measure::test {
namespace {

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

std::unique_ptr<Corridor> simulateCorridor() {
  auto c = std::make_unique<Corridor>();
  c->dir = traverse::test::processScratchDir("measure.corridor");
  std::filesystem::remove_all(c->dir);
  sim::SimulationSettings settings;
  settings.rig = "backpack-vlp16";
  settings.duration = 0.0;  // the whole walk, so the reference sees every room and door jamb
  settings.seed = 5;
  settings.cameras.enabled = false;
  // The reference and the truth need the walk, not the recording: skip the bag.
  auto scene = sim::loadScene("corridor-55m");
  if (!scene) {
    ADD_FAILURE() << scene.error().message;
    return c;
  }
  auto session = sim::Session::create(*scene, settings);
  if (!session) {
    ADD_FAILURE() << session.error().message;
    return c;
  }
  auto reference = (*session)->referenceCloud();
  if (!reference) {
    ADD_FAILURE() << reference.error().message;
    return c;
  }
  std::filesystem::create_directories(c->dir);
  c->cloudPath = c->dir + "/gt_cloud.ply";
  if (auto st = writeCloudFile(c->cloudPath, *reference); !st) {
    ADD_FAILURE() << st.error().message;
    return c;
  }
  std::ofstream(c->dir + "/truth.json") << sim::truthJson(*scene, (*session)->truth());
  auto cloud = readCloudFile(c->cloudPath);
  if (!cloud) {
    ADD_FAILURE() << cloud.error().message;
    return c;
  }
  c->cloud = std::move(*cloud);
  std::ifstream in(c->dir + "/truth.json");
  const auto truth = nlohmann::json::parse(in);
  for (const auto& d : truth.at("dimensions")) {
    TruthEntry e;
    e.name = d.at("name").get<std::string>();
    e.value = d.at("value").get<double>();
    e.measured = d.at("measured").get<double>();
    e.height = d.at("height").get<double>();
    e.from = vec3(d.at("from"));
    e.to = vec3(d.at("to"));
    c->truth.push_back(e);
  }
  return c;
}

struct Cleanup {
  ~Cleanup() {
    if (dir) std::filesystem::remove_all(*dir);
  }
  const std::string* dir = nullptr;
};

}  // namespace

const TruthEntry& Corridor::entry(const std::string& name) const {
  for (const auto& e : truth) {
    if (e.name == name) return e;
  }
  throw std::runtime_error("truth.json has no dimension '" + name + "'");
}

const Corridor& corridor() {
  static const std::unique_ptr<Corridor> c = simulateCorridor();
  static Cleanup cleanup{&c->dir};
  return *c;
}

}  // namespace traverse::measure::test
