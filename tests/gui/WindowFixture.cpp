#include "WindowFixture.hpp"

#include <QSignalSpy>
#include <QTest>

#include "io/cloud/CloudFile.hpp"
#include "window/CloudLoader.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui::test {

Result<PointCloud> writeAndRead(const QString& path, const PointCloud& cloud) {
  TRAVERSE_TRY(writeCloudFile(path.toStdString(), cloud));
  return readCloudFile(path.toStdString());
}

std::unique_ptr<MainWindow> shownWindow() {
  auto window = std::make_unique<MainWindow>();
  window->resize(1280, 1000);
  window->show();
  if (!QTest::qWaitForWindowExposed(window.get())) return nullptr;
  return window;
}

bool openAndWait(MainWindow& window, const QStringList& paths) {
  QSignalSpy idle(window.loader(), &CloudLoader::idle);
  window.openFiles(paths);
  return idle.wait(60000);
}

}  // namespace traverse::gui::test
