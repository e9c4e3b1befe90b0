#pragma once
// The window's view settings as engine/project's ViewState: colour mode, point size,
// eye-dome lighting, the height clip and the camera (world metres: the scene origin added).
// apply* also sets the View menu's check marks (actions found by object name: colourHeight,
// colourIntensity, ..., pointSize0..6, viewEdl, viewClip). Threading: UI thread only.
#include <QString>
#include <optional>

#include "project/Project.hpp"

namespace traverse::gui {

class MainWindow;
enum class ColourMode;

QString colourModeName(ColourMode mode);  // "height", "intensity", ...
std::optional<ColourMode> parseColourMode(const QString& name);

project::ViewState captureViewState(const MainWindow& window);  // with the camera
// Applies everything `state` holds; the camera only when it has one (then renders).
void applyViewState(MainWindow& window, const project::ViewState& state);

}  // namespace traverse::gui
