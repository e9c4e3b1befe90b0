#pragma once
// How the window tests set up: a cloud written where the window will read it, a main window
// shown at the tests' size, files opened and waited for.
#include <QStringList>
#include <memory>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"

namespace traverse::gui {
class MainWindow;
}

namespace traverse::gui::test {

// `cloud` written to `path` and read back: what the window will hold (float positions).
Result<PointCloud> writeAndRead(const QString& path, const PointCloud& cloud);

// A main window at 1280 x 1000 (the screenshots' size), shown; null when it was not exposed
// within QTest's default timeout.
std::unique_ptr<MainWindow> shownWindow();

// Opens `paths` in `window` and waits (60 s at the most) for its loader to be idle.
bool openAndWait(MainWindow& window, const QStringList& paths);

}  // namespace traverse::gui::test
