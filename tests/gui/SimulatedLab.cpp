#include "SimulatedLab.hpp"

#include "WindowFixture.hpp"
#include "window/MainWindow.hpp"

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

Result<OpenedLab> openLabReference(const QString& dir) {
  auto lab = simulateLabReference();
  if (!lab) return lab.error();
  const QString path = dir + QStringLiteral("/lab.ply");
  auto reread = writeAndRead(path, lab->cloud);
  if (!reread) return reread.error();
  OpenedLab out;
  out.cloud = std::move(*reread);
  out.truth = std::move(lab->truth);
  out.window = shownWindow();
  if (out.window == nullptr) return Error::invalid("the main window was not exposed");
  if (!openAndWait(*out.window, {path})) return Error::invalid("the window did not load " + path.toStdString());
  return out;
}

}  // namespace traverse::gui::test
