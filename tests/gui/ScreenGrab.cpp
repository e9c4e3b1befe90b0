// gui_screen_grab NAME: waits (up to 30 s) until the X screen shows colour-mapped points,
// then saves the whole screen as artifacts/NAME.png. Exit 0 when points showed, 1 if not.
// Used by gui.startup, which runs `traverse simple.las` under Xvfb beside it.
#include <QGuiApplication>
#include <QScreen>
#include <QTest>
#include <QTextStream>
#include <QElapsedTimer>

#include "ImageChecks.hpp"

int main(int argc, char** argv) {
  QGuiApplication app(argc, argv);
  const QString name = argc > 1 ? QString::fromLocal8Bit(argv[1]) : QStringLiteral("screen");
  QElapsedTimer clock;
  clock.start();
  QImage screen;
  double coloured = 0.0;
  while (clock.elapsed() < 30000) {
    QTest::qWait(500);
    screen = QGuiApplication::primaryScreen()->grabWindow(0).toImage();
    coloured = traverse::gui::test::saturatedFraction(screen);
    if (coloured > 0.005) break;
  }
  traverse::gui::test::saveArtifact(screen, name);
  QTextStream(stdout) << "coloured points cover " << coloured * 100.0 << " % of the screen after "
                      << clock.elapsed() / 1000.0 << " s\n";
  return coloured > 0.005 ? 0 : 1;
}
