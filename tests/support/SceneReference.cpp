#include "SceneReference.hpp"

#include <gtest/gtest.h>

namespace traverse::test {

SceneReference sceneReference(const std::string& name, std::uint64_t seed) {
  auto scene = sim::loadScene(name);
  EXPECT_TRUE(scene.ok()) << name;
  if (!scene) return {};
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.seed = seed;
  s.cameras.enabled = false;
  s.people = false;
  auto session = sim::Session::create(*scene, s);
  EXPECT_TRUE(session.ok()) << session.error().message;
  if (!session) return {};
  auto ref = (*session)->referenceCloud();
  EXPECT_TRUE(ref.ok()) << ref.error().message;
  if (!ref) return {};
  return {std::move(*ref), (*session)->truth(), *scene};
}

}  // namespace traverse::test
