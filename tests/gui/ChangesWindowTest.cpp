// Tools > Changes… (issue 13): a change detection's folder (changes.json from the engine's
// writer and its changes.ply) opens in the window: the cloud comes in as a layer, the dock
// lists one row per change with its class, points and box, the boxes are drawn in their
// class colours over the cloud (pixels of each colour on screen), and a file that is not a
// changes.json is refused with one sentence. Screenshot in tests/gui/artifacts/.
#include <QAction>
#include <QApplication>
#include <QLabel>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <fstream>
#include <memory>

#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowTestMain.hpp"
#include "changes/Changes.hpp"
#include "io/cloud/CloudFile.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/changes/ChangeBoxes.hpp"
#include "window/changes/ChangesDock.hpp"
#include "window/changes/ChangesFeature.hpp"

namespace traverse::gui::test {

using changes::Change;
using changes::ChangeClass;

class ChangesWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase() { window_.reset(); }
  void folderOpensWithRowsAndColouredBoxes();
  void refusesAFileThatIsNoChangesJson();

 private:
  std::unique_ptr<MainWindow> window_;
  QTemporaryDir scratch_;
  changes::ChangeResult result_;
};

namespace {

Change box(ChangeClass c, Eigen::Vector3d min, Eigen::Vector3d max, std::size_t points) {
  Change change;
  change.changeClass = c;
  change.min = min;
  change.max = max;
  change.points = points;
  change.volume = (max - min).prod();
  return change;
}

// Pixels within 40 of `colour` in every channel.
std::size_t pixelsNear(const QImage& image, const QColor& colour) {
  std::size_t n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor p = image.pixelColor(x, y);
      n += std::abs(p.red() - colour.red()) < 40 && std::abs(p.green() - colour.green()) < 40 &&
           std::abs(p.blue() - colour.blue()) < 40;
    }
  }
  return n;
}

}  // namespace

void ChangesWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  auto lab = simulateLabReference();
  QVERIFY(lab.ok());
  // Boxes in the lab (world frame, metres): a cabinet added, a table removed, a chair moved
  // 2 m, and a box behind a closed door the first epoch never saw.
  result_.changes = {box(ChangeClass::Added, {2, 4.5, 0}, {3, 5.3, 1.8}, 900),
                     box(ChangeClass::Removed, {6, 1, 0}, {7.6, 1.8, 0.75}, 700),
                     box(ChangeClass::Moved, {9, 3, 0}, {9.5, 3.5, 0.9}, 300),
                     box(ChangeClass::Unobserved, {11.5, 0.3, 0}, {12.5, 1.3, 1.0}, 200)};
  result_.changes[2].fromMin = {9, 1, 0};
  result_.changes[2].fromMax = {9.5, 1.5, 0.9};
  result_.registration.rmse = 0.012;
  result_.levelOfDetection = 0.042;
  std::ofstream(scratch_.filePath(QStringLiteral("changes.json")).toStdString())
      << changes::changesJson(result_, changes::ChangeSettings{});
  QVERIFY(writeCloudFile(scratch_.filePath(QStringLiteral("changes.ply")).toStdString(), lab->cloud)
              .ok());
  window_ = std::make_unique<MainWindow>();
  window_->resize(1280, 1000);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void ChangesWindowTest::folderOpensWithRowsAndColouredBoxes() {
  ChangesFeature* feature = window_->changes();
  QVERIFY(feature != nullptr);
  QSignalSpy finished(feature, &ChangesFeature::finished);
  QVERIFY(feature->open(scratch_.path()).ok());  // the folder: changes.json and changes.ply
  QVERIFY(finished.wait(60000));
  QCOMPARE(window_->view()->layerCount(), std::size_t{1});  // changes.ply came in
  QTableWidget* table = feature->dock()->table();
  QCOMPARE(table->rowCount(), 4);
  const char* names[] = {"added", "removed", "moved", "unobserved"};
  for (int row = 0; row < 4; ++row) {
    QCOMPARE(table->item(row, 0)->text(), QString::fromLatin1(names[row]));
    QCOMPARE(table->item(row, 1)->text(),
             QLocale().toString(
                 static_cast<qulonglong>(result_.changes[static_cast<std::size_t>(row)].points)));
  }
  QCOMPARE(table->item(0, 3)->text(), QStringLiteral("2.50, 4.90, 0.90"));  // the box's centre
  QVERIFY(feature->dock()->summaryLabel()->text().contains(
      QStringLiteral("1 added, 1 removed, 1 moved, 1 unobserved; registration RMSE 12.0 mm")));
  QCOMPARE(feature->boxes()->boxCount(), std::size_t{5});  // the moved one's old place too
  // Each class's colour is on screen where the boxes' lines are: pixels of that colour with
  // the boxes drawn, less those of the cloud's own colouring without them. Measured 270
  // (added), 270 (removed), 180 (moved), 377 (unobserved) in a top view; bound 50.
  window_->view()->setClipAbove(2.0);  // the boxes stand under the ceiling
  window_->view()->setViewDirection(ViewDirection::Top);
  const QImage shot = window_->view()->grabImage();
  feature->boxes()->clear();
  const QImage bare = window_->view()->grabImage();
  feature->boxes()->show(feature->file()->changes);
  for (auto c :
       {ChangeClass::Added, ChangeClass::Removed, ChangeClass::Moved, ChangeClass::Unobserved}) {
    const QColor colour = ChangeBoxes::colourOf(c);
    const auto n =
        static_cast<long>(pixelsNear(shot, colour)) - static_cast<long>(pixelsNear(bare, colour));
    qInfo("%s: %ld pixels of its colour more with the boxes", changes::changeClassName(c), n);
    QVERIFY(n > 50);
  }
  table->selectRow(1);
  QApplication::processEvents();
  saveArtifact(window_->grab().toImage(), QStringLiteral("changes-boxes"));
}

void ChangesWindowTest::refusesAFileThatIsNoChangesJson() {
  const QString path = scratch_.filePath(QStringLiteral("planes.json"));
  std::ofstream(path.toStdString()) << "{\"planes\": []}\n";
  ChangesFeature* feature = window_->changes();
  const Status st = feature->open(path);
  QVERIFY(!st.ok());
  QCOMPARE(QString::fromStdString(st.error().message),
           QStringLiteral("changes.json: no \"changes\" list; is this a changes.json?"));
  QCOMPARE(feature->dock()->summaryLabel()->text(), QString::fromStdString(st.error().message));
  QCOMPARE(feature->dock()->table()->rowCount(), 4);  // the last file stays shown
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::ChangesWindowTest)
#include "ChangesWindowTest.moc"
