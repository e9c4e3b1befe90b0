#pragma once
// What the window test programs share: the real sample files and main().
//
//   TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::WindowTest)
//
// runs the QTest object in a QApplication with VTK's surface format and a settings folder of
// its own (the user's saved view, layout and recent files neither change what is tested nor
// are changed by it).
#include <QApplication>
#include <QSettings>
#include <QString>
#include <QTemporaryDir>
#include <QTest>

#include "window/Window.hpp"

namespace traverse::gui::test {

#ifdef TRAVERSE_SHARED_DATA_DEFAULT
// A file under ../shared/data/real (TRAVERSE_SHARED_DATA overrides the configured folder).
inline QString realData(const QString& relative) {
  const QByteArray env = qgetenv("TRAVERSE_SHARED_DATA");
  const QString root = env.isEmpty() ? QStringLiteral(TRAVERSE_SHARED_DATA_DEFAULT)
                                     : QString::fromLocal8Bit(env);
  return root + QLatin1Char('/') + relative;
}

// The real LAS sample most window tests open.
inline QString simpleLas() { return realData(QStringLiteral("pointcloud/las/simple.las")); }
#endif

template <class Test>
int runWindowTest(int argc, char** argv) {
  useVtkSurfaceFormat();
  QTemporaryDir settings;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings.path());
  QApplication app(argc, argv);
  Test test;
  return QTest::qExec(&test, argc, argv);
}

}  // namespace traverse::gui::test

#define TRAVERSE_WINDOW_TEST_MAIN(TestClass)                               \
  int main(int argc, char** argv) {                                       \
    return traverse::gui::test::runWindowTest<TestClass>(argc, argv);     \
  }
