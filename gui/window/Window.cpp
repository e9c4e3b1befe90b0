#include "Window.hpp"

#include <QApplication>
#include <QIcon>
#include <QStringList>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include "MainWindow.hpp"

static void initWindowResources() { Q_INIT_RESOURCE(window); }  // the .qrc of a static library

namespace traverse::gui {

void useVtkSurfaceFormat() {
  // VTK needs its OpenGL format on every context, so it must be the default before Qt starts.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
}

int runWindow(int argc, char** argv) {
  useVtkSurfaceFormat();
  QApplication app(argc, argv);
  initWindowResources();
  QApplication::setApplicationName(QStringLiteral("Traverse"));
  QApplication::setOrganizationName(QStringLiteral("Traverse"));
  QApplication::setApplicationVersion(QStringLiteral(TRAVERSE_VERSION));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/traverse.svg")));

  MainWindow window;
  window.show();
  QStringList files = QApplication::arguments();
  files.removeFirst();
  window.openFiles(files);
  return QApplication::exec();
}

}  // namespace traverse::gui
