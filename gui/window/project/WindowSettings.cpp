#include "WindowSettings.hpp"

#include <QDockWidget>
#include <QSettings>

#include "ViewStateIO.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui {
namespace {

QSettings settings() { return QSettings(QStringLiteral("Traverse"), QStringLiteral("traverse")); }

// Docks shown by their feature when there is something in them.
constexpr const char* kContentDocks[] = {"SectionDock", "poseTreeDock", "imagePairDock"};

}  // namespace

void saveWindowSettings(const MainWindow& window) {
  QSettings s = settings();
  s.setValue(QStringLiteral("window/geometry"), window.saveGeometry());
  s.setValue(QStringLiteral("window/state"), window.saveState());
  const CloudView& view = *window.view();
  s.setValue(QStringLiteral("view/colourMode"), colourModeName(view.colourMode()));
  s.setValue(QStringLiteral("view/pointSize"), static_cast<double>(view.pointSize()));
  s.setValue(QStringLiteral("view/eyeDomeLighting"), view.eyeDomeLighting());
  s.setValue(QStringLiteral("view/lodThreshold"), static_cast<qulonglong>(view.lodThreshold()));
}

void restoreWindowSettings(MainWindow& window) {
  QSettings s = settings();
  CloudView& view = *window.view();
  view.setLodThreshold(static_cast<std::size_t>(
      s.value(QStringLiteral("view/lodThreshold"), qulonglong{kDefaultLodPoints}).toULongLong()));
  if (s.contains(QStringLiteral("window/geometry"))) {
    window.restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
  }
  if (s.contains(QStringLiteral("window/state"))) {
    window.restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    for (const char* name : kContentDocks) {
      if (auto* dock = window.findChild<QDockWidget*>(QLatin1String(name))) dock->hide();
    }
  }
  if (!s.contains(QStringLiteral("view/colourMode"))) return;
  project::ViewState state;
  state.colourMode = s.value(QStringLiteral("view/colourMode")).toString().toStdString();
  state.pointSize = s.value(QStringLiteral("view/pointSize"), 0.0).toDouble();
  state.eyeDomeLighting = s.value(QStringLiteral("view/eyeDomeLighting"), false).toBool();
  applyViewState(window, state);
}

}  // namespace traverse::gui
