// The Traverse window end to end: real files go through the same CloudLoader path the File >
// Open menu uses, are rendered by VTK (under Xvfb with Mesa), and the tests look at the
// pixels. Screenshots land in tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QDir>
#include <QFileInfo>
#include <QMenu>
#include <QApplication>
#include <QDropEvent>
#include <QFile>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressDialog>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <QUrl>
#include <memory>

#include "BagFixture.hpp"
#include "io/recording/RecordingExport.hpp"
#include "ImageChecks.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "io/cloud/CloudFile.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/LayersDock.hpp"
#include "window/MainWindow.hpp"
#include "window/RecentFiles.hpp"
#include "window/Window.hpp"

namespace traverse::gui::test {
class WindowTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup();
  void opensRealLasWithEveryPoint();
  void rendersTheCloud();
  void intensityColouringChangesTheImage();
  void layerCheckBoxHidesTheCloud();
  void viewDirectionsKeepTheCloudInView();
  void droppedFileOpens();
  void brokenFileShowsTheEngineMessage();
  void bagCloudsBecomeLayers();
  void bagBeyondTheLimitSaysSo();
  void realBagWithoutCloudsSaysSo();
  void ros2AndPcapRecordingsBecomeLayers();
  void cancelStopsTheLoad();
  void recentFilesRememberWhatWasOpened();

 private:
  bool openAndWait(const QStringList& paths);
  QImage grabView() { return window_->view()->grabImage(); }

  std::unique_ptr<MainWindow> window_;
  QTemporaryDir scratch_;
};

void WindowTest::init() {
  QVERIFY(scratch_.isValid());
  window_ = std::make_unique<MainWindow>();
  window_->resize(1280, 800);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void WindowTest::cleanup() {
  for (QWidget* widget : QApplication::topLevelWidgets()) {
    if (qobject_cast<QMessageBox*>(widget) != nullptr) widget->close();
  }
  window_.reset();
}

bool WindowTest::openAndWait(const QStringList& paths) {
  if (!test::openAndWait(*window_, paths)) return false;
  QTest::qWait(50);  // let the view repaint
  return true;
}

void WindowTest::opensRealLasWithEveryPoint() {
  const auto info = probeCloudFile(simpleLas().toStdString());
  QVERIFY2(info.ok(), info.ok() ? "" : info.error().message.c_str());
  QVERIFY(info->pointCount > 0);
  QVERIFY(openAndWait({simpleLas()}));
  QCOMPARE(window_->view()->layerCount(), std::size_t{1});
  QCOMPARE(window_->view()->layerPointCount(0), info->pointCount);
  QCOMPARE(window_->view()->renderedPointCount(), info->pointCount);
  QCOMPARE(window_->fileText(), QStringLiteral("simple.las"));
  QVERIFY(window_->pointCountText().startsWith(QLocale().toString(qulonglong(info->pointCount))));
  QTreeWidget* tree = window_->layers()->tree();
  QCOMPARE(tree->topLevelItemCount(), 1);
  QCOMPARE(tree->topLevelItem(0)->text(0), QStringLiteral("simple.las"));
  QCOMPARE(tree->topLevelItem(0)->checkState(0), Qt::Checked);
}

void WindowTest::rendersTheCloud() {
  QVERIFY(openAndWait({simpleLas()}));
  const QImage image = grabView();
  QVERIFY(!image.isNull());
  const double drawn = nonBackgroundFraction(image, CloudView::backgroundColour());
  qInfo("simple.las covers %.1f %% of the view", 100.0 * drawn);
  QVERIFY(!saveArtifact(image, QStringLiteral("simple_las_view_height")).isEmpty());
  QVERIFY(!saveArtifact(window_->grab().toImage(), QStringLiteral("simple_las_window")).isEmpty());
  QVERIFY2(drawn > 0.01, "the view is (nearly) blank");
}

void WindowTest::intensityColouringChangesTheImage() {
  QVERIFY(openAndWait({simpleLas()}));
  const QImage byHeight = grabView();
  QAction* intensity = window_->colourAction(ColourMode::Intensity);
  QVERIFY(intensity->isEnabled());  // simple.las carries intensity
  intensity->trigger();
  QCOMPARE(window_->view()->colourMode(), ColourMode::Intensity);
  const QImage byIntensity = grabView();
  const double changed = differingFraction(byHeight, byIntensity);
  qInfo("intensity colouring changed %.1f %% of the pixels", 100.0 * changed);
  QVERIFY(changed > 0.005);
  QVERIFY(nonBackgroundFraction(byIntensity, CloudView::backgroundColour()) > 0.01);
  saveArtifact(byIntensity, QStringLiteral("simple_las_view_intensity"));
  window_->colourAction(ColourMode::Height)->trigger();
  QVERIFY(differingFraction(byHeight, grabView()) < 0.001);  // and back
}

void WindowTest::layerCheckBoxHidesTheCloud() {
  QVERIFY(openAndWait({simpleLas()}));
  QTreeWidgetItem* item = window_->layers()->tree()->topLevelItem(0);
  item->setCheckState(0, Qt::Unchecked);
  QCOMPARE(window_->view()->renderedPointCount(), std::size_t{0});
  QVERIFY(window_->pointCountText().startsWith(QLatin1Char('0')));
  QVERIFY(nonBackgroundFraction(grabView(), CloudView::backgroundColour()) < 0.001);
  item->setCheckState(0, Qt::Checked);
  QVERIFY(nonBackgroundFraction(grabView(), CloudView::backgroundColour()) > 0.01);
}

void WindowTest::viewDirectionsKeepTheCloudInView() {
  QVERIFY(openAndWait({simpleLas()}));
  const QImage opened = grabView();  // a new cloud opens in the iso view
  window_->view()->setViewDirection(ViewDirection::Top);
  const QImage top = grabView();
  QVERIFY(differingFraction(opened, top) > 0.005);
  for (auto direction : {ViewDirection::Front, ViewDirection::Side, ViewDirection::Iso}) {
    window_->view()->setViewDirection(direction);
    const QImage image = grabView();
    QVERIFY(nonBackgroundFraction(image, CloudView::backgroundColour()) > 0.005);
    QVERIFY(differingFraction(top, image) > 0.005);
  }
  saveArtifact(grabView(), QStringLiteral("simple_las_view_iso"));
}

void WindowTest::droppedFileOpens() {
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(simpleLas())});
  QDragEnterEvent enter(QPoint(600, 400), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &enter);
  QVERIFY(enter.isAccepted());
  QSignalSpy idle(window_->loader(), &CloudLoader::idle);
  QDropEvent drop(QPointF(600, 400), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &drop);
  QVERIFY(idle.wait(60000));
  QCOMPARE(window_->view()->layerCount(), std::size_t{1});
  QCOMPARE(window_->fileText(), QStringLiteral("simple.las"));
}

void WindowTest::brokenFileShowsTheEngineMessage() {
  // A LAS header cut short after the signature: what a failed download leaves.
  const QString path = scratch_.filePath(QStringLiteral("broken.las"));
  QFile original(simpleLas());
  QVERIFY(original.open(QIODevice::ReadOnly));
  QFile broken(path);
  QVERIFY(broken.open(QIODevice::WriteOnly));
  broken.write(original.read(60));
  broken.close();
  QSignalSpy failed(window_->loader(), &CloudLoader::failed);
  QVERIFY(openAndWait({path}));
  QCOMPARE(failed.count(), 1);
  const QString message = failed.at(0).at(1).toString();
  QVERIFY2(message.contains(QStringLiteral("broken.las")), qPrintable(message));
  QMessageBox* box = nullptr;
  for (QWidget* widget : QApplication::topLevelWidgets()) {
    if (auto* b = qobject_cast<QMessageBox*>(widget); b != nullptr && b->isVisible()) box = b;
  }
  QVERIFY(box != nullptr);
  QCOMPARE(box->text(), message);
  QCOMPARE(window_->view()->layerCount(), std::size_t{0});
}

void WindowTest::bagCloudsBecomeLayers() {
  const QString path = scratch_.filePath(QStringLiteral("room.bag"));
  const auto written = writeScanBag(path.toStdString(), 3);
  QVERIFY2(written.ok(), written.ok() ? "" : written.error().message.c_str());
  std::size_t total = 0;
  for (const PointCloud& cloud : *written) total += cloud.size();
  QVERIFY(openAndWait({path}));
  QCOMPARE(window_->view()->layerCount(), written->size());
  QCOMPARE(window_->view()->renderedPointCount(), total);
  QTreeWidgetItem* file = window_->layers()->tree()->topLevelItem(0);
  QCOMPARE(file->text(0), QStringLiteral("room.bag"));
  QCOMPARE(file->childCount(), 3);
  QVERIFY(file->child(0)->text(0).contains(QStringLiteral("/velodyne_points")));
  QVERIFY(file->child(0)->toolTip(0).contains(QStringLiteral("no trajectory")));
  const QImage byHeight = grabView();
  QVERIFY(nonBackgroundFraction(byHeight, CloudView::backgroundColour()) > 0.01);
  QAction* ring = window_->colourAction(ColourMode::Ring);
  QVERIFY(ring->isVisible());  // the sweeps carry ring
  ring->trigger();
  QVERIFY(differingFraction(byHeight, grabView()) > 0.005);
  file->child(1)->setCheckState(0, Qt::Unchecked);
  QCOMPARE(window_->view()->renderedPointCount(), total - (*written)[1].size());
  QCOMPARE(file->checkState(0), Qt::PartiallyChecked);
  window_->view()->setViewDirection(ViewDirection::Iso);
  saveArtifact(window_->grab().toImage(), QStringLiteral("room_bag_window_ring"));
}

void WindowTest::bagBeyondTheLimitSaysSo() {
  const QString path = scratch_.filePath(QStringLiteral("long.bag"));
  const auto written = writeScanBag(path.toStdString(), 4);
  QVERIFY2(written.ok(), written.ok() ? "" : written.error().message.c_str());
  window_->loader()->setMaxBagClouds(3);
  QVERIFY(openAndWait({path}));
  QCOMPARE(window_->view()->layerCount(), std::size_t{3});
  QCOMPARE(window_->layers()->tree()->topLevelItem(0)->childCount(), 3);
  const QString note = window_->statusBar()->currentMessage();
  QVERIFY2(note.contains(QStringLiteral("first 3")), qPrintable(note));
}

// The window opens what the SLAM reads (issue 17): the same sweeps as an MCAP file and a ROS 2
// bag folder (by its metadata.yaml) give the bag's layers; a real VeloView pcap its sweeps.
void WindowTest::ros2AndPcapRecordingsBecomeLayers() {
  const QString bag = scratch_.filePath(QStringLiteral("room.bag"));
  const auto written = writeScanBag(bag.toStdString(), 3);
  QVERIFY2(written.ok(), written.ok() ? "" : written.error().message.c_str());
  std::size_t total = 0;
  for (const PointCloud& cloud : *written) total += cloud.size();
  const QString mcap = scratch_.filePath(QStringLiteral("room.mcap"));
  const QString folder = scratch_.filePath(QStringLiteral("room_rosbag2"));
  ExportSettings settings;
  QVERIFY(exportRecording(bag.toStdString(), mcap.toStdString(), settings).ok());
  settings.format = "rosbag2";
  QVERIFY(exportRecording(bag.toStdString(), folder.toStdString(), settings).ok());
  std::size_t files = 0;
  for (const QString& path : {mcap, folder + QStringLiteral("/metadata.yaml")}) {
    QVERIFY(openAndWait({path}));
    ++files;
    QCOMPARE(window_->view()->layerCount(), files * written->size());
    QCOMPARE(window_->view()->renderedPointCount(), files * total);
  }
  QVERIFY(openAndWait({realData(QStringLiteral("velodyne/vlp16_gps_mrpt.pcap"))}));
  QVERIFY(window_->view()->layerCount() >= 2 * written->size() + 4);  // ~4 revolutions
  QVERIFY(window_->view()->renderedPointCount() > 2 * total + 10000);
  QCOMPARE(window_->layers()->tree()->topLevelItemCount(), 3);
}

void WindowTest::realBagWithoutCloudsSaysSo() {
  // A real recording holding only sensor_msgs/Imu: nothing to show, and the user is told why.
  const QString path = realData(QStringLiteral("rosbag/imu_stationary_serpent.bag"));
  QSignalSpy failed(window_->loader(), &CloudLoader::failed);
  QVERIFY(openAndWait({path}));
  QCOMPARE(failed.count(), 1);
  const QString message = failed.at(0).at(1).toString();
  QVERIFY2(message.contains(QStringLiteral("imu_stationary_serpent.bag")) &&
               message.contains(QStringLiteral("PointCloud2")),
           qPrintable(message));
  QCOMPARE(window_->view()->layerCount(), std::size_t{0});
  QCOMPARE(window_->layers()->tree()->topLevelItemCount(), 0);
}

void WindowTest::cancelStopsTheLoad() {
  const QString path = scratch_.filePath(QStringLiteral("long_walk.bag"));
  const auto written = writeScanBag(path.toStdString(), 40);  // ~13 MB of sweeps
  QVERIFY2(written.ok(), written.ok() ? "" : written.error().message.c_str());
  QSignalSpy cancelled(window_->loader(), &CloudLoader::cancelled);
  QSignalSpy idle(window_->loader(), &CloudLoader::idle);
  window_->openFiles({path, simpleLas()});  // Cancel drops the rest of the batch too
  auto* dialog = window_->findChild<QProgressDialog*>();
  QVERIFY(dialog != nullptr);
  auto* cancel = dialog->findChild<QPushButton*>();
  QVERIFY(cancel != nullptr);
  cancel->click();  // what the user's click does, while the worker reads
  QVERIFY(idle.wait(60000));
  QCOMPARE(cancelled.count(), 1);
  QCOMPARE(window_->view()->layerCount(), std::size_t{0});
  QVERIFY(window_->statusBar()->currentMessage().contains(QStringLiteral("cancelled")));
}

void WindowTest::recentFilesRememberWhatWasOpened() {
  QVERIFY(openAndWait({simpleLas()}));
  const QString las = QDir::cleanPath(QFileInfo(simpleLas()).absoluteFilePath());
  QStringList paths = window_->recentFiles()->paths();
  QVERIFY(!paths.isEmpty());
  QCOMPARE(paths.front(), las);
  // A restart lists it under File > Open Recent, and choosing it opens it again.
  window_ = std::make_unique<MainWindow>();
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  const QList<QAction*> actions = window_->recentFiles()->menu()->actions();
  QVERIFY(!actions.isEmpty());
  QCOMPARE(actions.front()->data().toString(), las);
  QSignalSpy idle(window_->loader(), &CloudLoader::idle);
  actions.front()->trigger();
  QVERIFY(idle.wait(60000));
  QCOMPARE(window_->view()->layerCount(), std::size_t{1});
  // Gone files are not offered; a file opened again moves to the top without duplicates.
  window_->recentFiles()->add(scratch_.filePath(QStringLiteral("gone.ply")));
  window_->recentFiles()->add(las);
  paths = window_->recentFiles()->paths();
  QCOMPARE(paths.count(las), 1);
  QCOMPARE(paths.front(), las);
  QVERIFY(!paths.join(QLatin1Char(' ')).contains(QStringLiteral("gone.ply")));
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::WindowTest)

#include "WindowTest.moc"
