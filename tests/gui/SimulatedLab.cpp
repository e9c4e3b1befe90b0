#include "SimulatedLab.hpp"

namespace traverse::gui::test {

Result<LabReference> simulateLabReference() {
  auto scene = sim::loadScene("lab-13m");
  if (!scene) return scene.error();
  sim::SimulationSettings settings;
  settings.rig = "backpack-vlp16";
  settings.seed = 3;
  settings.cameras.enabled = false;
  auto session = sim::Session::create(*scene, settings);
  if (!session) return session.error();
  auto reference = (*session)->referenceCloud();
  if (!reference) return reference.error();
  LabReference lab;
  lab.cloud = std::move(*reference);
  lab.truth = (*session)->truth();
  return lab;
}

}  // namespace traverse::gui::test
