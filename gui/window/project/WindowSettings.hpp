#pragma once
// The user's window settings, kept in QSettings ("Traverse"/"traverse", like RecentFiles) so
// they survive a restart: window geometry and dock layout (QMainWindow saveState), and the
// view preferences (colour mode, point size, eye-dome lighting, level-of-detail subset size).
// The camera is not kept (a project keeps its own). Keys: window/geometry, window/state,
// view/colourMode, view/pointSize, view/eyeDomeLighting, view/lodThreshold.
// Threading: UI thread only.
#include <cstddef>

namespace traverse::gui {

class MainWindow;

// The level-of-detail subset drawn while the camera moves when the user set none: sized for
// software OpenGL (Mesa llvmpipe draws ~0.6 M points/s here; see README's benchmark).
constexpr std::size_t kDefaultLodPoints = 300000;

void saveWindowSettings(const MainWindow& window);
// Restores what was saved; docks that only make sense with content (the SLAM docks, the
// Section dock) stay hidden until they get some.
void restoreWindowSettings(MainWindow& window);

}  // namespace traverse::gui
