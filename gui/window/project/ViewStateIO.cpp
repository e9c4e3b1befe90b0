#include "ViewStateIO.hpp"

#include <QAction>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui {
namespace {

constexpr std::pair<ColourMode, const char*> kModes[] = {
    {ColourMode::Height, "height"}, {ColourMode::Intensity, "intensity"},
    {ColourMode::Ring, "ring"},     {ColourMode::Pose, "pose"},
    {ColourMode::Plane, "plane"},   {ColourMode::Label, "label"}};

QAction* findAction(const MainWindow& window, const QString& name) {
  return window.findChild<QAction*>(name);
}

Eigen::Vector3d vec(const double* v) { return {v[0], v[1], v[2]}; }

void applyCamera(CloudView& view, const project::Camera& c) {
  vtkRenderer* renderer = view.renderer();
  if (renderer == nullptr) return;
  vtkCamera* camera = renderer->GetActiveCamera();
  const Eigen::Vector3d origin = view.sceneOrigin();
  const Eigen::Vector3d p = c.position - origin, f = c.focalPoint - origin;
  camera->SetPosition(p.x(), p.y(), p.z());
  camera->SetFocalPoint(f.x(), f.y(), f.z());
  camera->SetViewUp(c.viewUp.x(), c.viewUp.y(), c.viewUp.z());
  camera->SetViewAngle(c.viewAngle);
  camera->SetParallelProjection(c.parallel);
  camera->SetParallelScale(c.parallelScale);
  renderer->ResetCameraClippingRange();
  view.render();
}

}  // namespace

QString colourModeName(ColourMode mode) {
  for (const auto& [m, name] : kModes) {
    if (m == mode) return QString::fromLatin1(name);
  }
  return QStringLiteral("height");
}

std::optional<ColourMode> parseColourMode(const QString& name) {
  for (const auto& [m, text] : kModes) {
    if (name == QLatin1String(text)) return m;
  }
  return std::nullopt;
}

project::ViewState captureViewState(const MainWindow& window) {
  const CloudView& view = *window.view();
  project::ViewState state;
  state.colourMode = colourModeName(view.colourMode()).toStdString();
  state.pointSize = view.pointSize();
  state.eyeDomeLighting = view.eyeDomeLighting();
  state.clipAbove = view.clipAbove();
  if (vtkRenderer* renderer = view.renderer(); renderer != nullptr && view.layerCount() > 0) {
    vtkCamera* camera = renderer->GetActiveCamera();
    const Eigen::Vector3d origin = view.sceneOrigin();
    project::Camera c;
    c.position = vec(camera->GetPosition()) + origin;
    c.focalPoint = vec(camera->GetFocalPoint()) + origin;
    c.viewUp = vec(camera->GetViewUp());
    c.viewAngle = camera->GetViewAngle();
    c.parallel = camera->GetParallelProjection() != 0;
    c.parallelScale = camera->GetParallelScale();
    state.camera = c;
  }
  return state;
}

void applyViewState(MainWindow& window, const project::ViewState& state) {
  CloudView& view = *window.view();
  if (const auto mode = parseColourMode(QString::fromStdString(state.colourMode))) {
    view.setColourMode(*mode);
    QString action = QString::fromStdString(state.colourMode);
    action[0] = action[0].toUpper();
    if (QAction* a = findAction(window, QStringLiteral("colour") + action)) a->setChecked(true);
  }
  view.setPointSize(static_cast<float>(state.pointSize));
  const int px = static_cast<int>(state.pointSize + 0.5);
  if (QAction* a = findAction(window, QStringLiteral("pointSize%1").arg(px))) a->setChecked(true);
  if (QAction* edl = findAction(window, QStringLiteral("viewEdl"))) {
    edl->setChecked(state.eyeDomeLighting);  // toggled() sets the view
  }
  view.setEyeDomeLighting(state.eyeDomeLighting);
  view.setClipAbove(state.clipAbove);
  if (QAction* clip = findAction(window, QStringLiteral("viewClip"))) {
    clip->setChecked(state.clipAbove.has_value());  // no triggered(): no dialog
  }
  if (state.camera) {
    applyCamera(view, *state.camera);
  } else {
    view.render();
  }
}

}  // namespace traverse::gui
