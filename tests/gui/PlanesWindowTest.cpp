// Tools > Planes… end to end (issue 13): the simulated lab-13m reference cloud (13.0 x 5.5 x
// 2.3 m, truth from engine/sim) is opened in the window; Find Planes lists exactly the planes
// engine/segment finds on the same cloud (floor, ceiling, walls, pillars), colours the layer
// by plane, and clicking two opposite walls shows the room's width and length. The colouring
// is a view mode: Colour by Height gives the picture from before back. Export writes the
// engine's planes.json; a cancelled run and the refused inputs leave things as they were.
// Screenshots land in tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <memory>

#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "io/cloud/CloudFile.hpp"
#include "segment/PlanesJson.hpp"
#include "window/BackgroundJob.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/JobControls.hpp"
#include "window/MainWindow.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/planes/PlaneHighlight.hpp"
#include "window/planes/PlanesDock.hpp"
#include "window/planes/PlanesFeature.hpp"

namespace traverse::gui::test {

using segment::Plane;
using segment::PlaneClass;

class PlanesWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase() { window_.reset(); }
  void rowsAreTheEnginesPlanesAndTheLayerIsColoured();
  void twoOppositeWallsShowTheRoomsWidthAndLength();
  void colouringIsAViewMode();
  void exportWritesTheEnginesPlanesJson();
  void cancelKeepsTheLastResult();
  void refusesMissingEmptyAndTinyLayers();

 private:
  // Runs Find Planes from the dock's button and returns the status line it ended with.
  QString findFromTheDock();
  // Clicks the table row of plane `id` (with Ctrl: adds it to the selection).
  void clickRow(int id, Qt::KeyboardModifiers modifiers = Qt::NoModifier);
  // The plane of class c facing `axis` within 2 deg whose world offset is nearest `d`.
  const Plane* nearest(PlaneClass c, const Eigen::Vector3d& axis, double d) const;
  double truth(const std::string& name) const;

  std::unique_ptr<MainWindow> window_;
  PlanesFeature* feature_ = nullptr;
  PlanesDock* dock_ = nullptr;
  QTemporaryDir scratch_;
  PointCloud cloud_;
  std::vector<sim::MeasuredDimension> truth_;
  segment::PlaneResult engine_;
  QImage heightBefore_, byPlane_;
};

void PlanesWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  auto lab = openLabReference(scratch_.path());
  QVERIFY2(lab.ok(), lab.ok() ? "" : lab.error().message.c_str());
  truth_ = std::move(lab->truth);
  cloud_ = std::move(lab->cloud);
  window_ = std::move(lab->window);
  QCOMPARE(window_->view()->layerPointCount(0), cloud_.size());
  feature_ = window_->planes();
  QVERIFY(feature_ != nullptr);
  dock_ = feature_->dock();
}

QString PlanesWindowTest::findFromTheDock() {
  QSignalSpy finished(feature_, &PlanesFeature::finished);
  QTest::mouseClick(dock_->controls()->startButton(), Qt::LeftButton);
  if (finished.isEmpty() && !finished.wait(240000)) return QStringLiteral("(no answer)");
  return finished.takeFirst().at(0).toString();
}

void PlanesWindowTest::clickRow(int id, Qt::KeyboardModifiers modifiers) {
  QTableWidget* table = dock_->table();
  for (int row = 0; row < table->rowCount(); ++row) {
    if (table->item(row, 0)->data(Qt::UserRole).toInt() != id) continue;
    table->scrollToItem(table->item(row, 1));
    QTest::mouseClick(table->viewport(), Qt::LeftButton, modifiers,
                      table->visualItemRect(table->item(row, 1)).center());
    return;
  }
  QFAIL(qPrintable(QStringLiteral("no row for plane %1").arg(id)));
}

const Plane* PlanesWindowTest::nearest(PlaneClass c, const Eigen::Vector3d& axis, double d) const {
  const Plane* best = nullptr;
  auto world = [this](const Plane& p) { return p.d + p.normal.dot(cloud_.origin); };
  for (const auto& p : feature_->result()->planes) {
    if (p.planeClass != c || std::abs(p.normal.dot(axis)) < std::cos(2.0 * M_PI / 180)) continue;
    if (!best || std::abs(world(p) - d) < std::abs(world(*best) - d)) best = &p;
  }
  return best;
}

double PlanesWindowTest::truth(const std::string& name) const {
  for (const auto& t : truth_) {
    if (t.truth.name == name && t.complete) return t.measured;
  }
  qFatal("lab-13m's truth has no measured %s", name.c_str());
}

void PlanesWindowTest::rowsAreTheEnginesPlanesAndTheLayerIsColoured() {
  feature_->planesAction()->trigger();
  QVERIFY(dock_->isVisible());
  QCOMPARE(dock_->layer(), 0);
  window_->colourAction(ColourMode::Height)->trigger();
  heightBefore_ = window_->view()->grabImage();  // the dock is open: same view size as later
  const QString status = findFromTheDock();
  qInfo("%s", qPrintable(status));
  QVERIFY2(status.contains(QStringLiteral("planes in layer 1")), qPrintable(status));
  QVERIFY(feature_->result() != nullptr);

  auto engine = segment::extractPlanes(cloud_.positions, dock_->settings());
  QVERIFY(engine.ok());
  engine_ = std::move(*engine);
  const auto& planes = feature_->result()->planes;
  QCOMPARE(dock_->table()->rowCount(), static_cast<int>(engine_.planes.size()));
  QCOMPARE(planes.size(), engine_.planes.size());
  int classes[5] = {};
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const int row = static_cast<int>(k);
    QCOMPARE(dock_->table()->item(row, 0)->text().toInt(), engine_.planes[k].id);
    QCOMPARE(dock_->table()->item(row, 1)->text(),
             QString::fromLatin1(segment::planeClassName(engine_.planes[k].planeClass)));
    QCOMPARE(planes[k].inliers, engine_.planes[k].inliers);
    QCOMPARE(dock_->table()->item(row, 4)->text(),
             QLocale().toString(static_cast<qulonglong>(engine_.planes[k].inliers)));
    ++classes[static_cast<int>(planes[k].planeClass)];
  }
  QVERIFY(feature_->result()->planeId == engine_.planeId);
  qInfo("%zu planes: %d floor, %d ceiling, %d wall, %d pillar, %d other", planes.size(), classes[0],
        classes[1], classes[2], classes[3], classes[4]);
  QVERIFY(classes[0] >= 1 && classes[1] >= 1 && classes[2] >= 4);
  // The floor and the ceiling at the lab's levels, each wall face at its place (the
  // engine's own test bounds the reference cloud's offsets by 5 mm).
  QVERIFY(nearest(PlaneClass::Floor, Eigen::Vector3d::UnitZ(), 0.0) != nullptr);
  QVERIFY(nearest(PlaneClass::Ceiling, Eigen::Vector3d::UnitZ(), truth("height")) != nullptr);

  QCOMPARE(window_->view()->colourMode(), ColourMode::Plane);
  QVERIFY(window_->measure()->action(QStringLiteral("colourPlane"))->isChecked());
  byPlane_ = window_->view()->grabImage();
  // Many plane colours on screen, and a different picture from the height colouring.
  QVERIFY(differingFraction(byPlane_, heightBefore_) > 0.05);
}

void PlanesWindowTest::twoOppositeWallsShowTheRoomsWidthAndLength() {
  QVERIFY(feature_->result() != nullptr);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  const double width = truth("width"), length = truth("length");
  const Plane* south = nearest(PlaneClass::Wall, y, 0.0);
  const Plane* north = nearest(PlaneClass::Wall, y, width);
  const Plane* west = nearest(PlaneClass::Wall, x, 0.0);
  const Plane* east = nearest(PlaneClass::Wall, x, length);
  QVERIFY(south && north && west && east);
  QVERIFY(south != north && west != east);

  clickRow(south->id);
  QCOMPARE(dock_->selectedPlanes(), std::vector<int>{south->id});
  QVERIFY2(
      dock_->selectionLabel()->text().startsWith(QStringLiteral("Plane %1 (wall)").arg(south->id)),
      qPrintable(dock_->selectionLabel()->text()));
  QCOMPARE(feature_->highlight()->pointCount(), south->inliers);
  QVERIFY(!feature_->pairDistance().has_value());

  clickRow(north->id, Qt::ControlModifier);
  QCOMPARE(dock_->selectedPlanes().size(), std::size_t{2});
  auto pair = feature_->pairDistance();
  QVERIFY(pair && pair->parallel);
  qInfo("width: walls %d and %d, %.5f m apart (truth %.5f m), %.3f deg; %s", south->id, north->id,
        pair->distance, width, pair->angleDeg, qPrintable(dock_->selectionLabel()->text()));
  // Measured 5.5000 m (and 13.0000 m below) on the noise-free reference for the truth's
  // 5.5000 m and 13.0000 m: under 0.1 mm. The bound of 5 mm is the engine test's for wall
  // offsets on this cloud.
  QVERIFY(std::abs(pair->distance - width) < 0.005);
  QVERIFY(dock_->selectionLabel()->text().contains(
      QStringLiteral("distance %1 m").arg(pair->distance, 0, 'f', 3)));
  QCOMPARE(feature_->highlight()->pointCount(), south->inliers + north->inliers);

  clickRow(west->id);
  clickRow(east->id, Qt::ControlModifier);
  pair = feature_->pairDistance();
  QVERIFY(pair && pair->parallel);
  qInfo("length: walls %d and %d, %.5f m apart (truth %.5f m)", west->id, east->id, pair->distance,
        length);
  QVERIFY(std::abs(pair->distance - length) < 0.005);

  // A wall and the floor meet: the angle, no distance.
  const Plane* floor = nearest(PlaneClass::Floor, Eigen::Vector3d::UnitZ(), 0.0);
  clickRow(west->id);
  clickRow(floor->id, Qt::ControlModifier);
  pair = feature_->pairDistance();
  QVERIFY(pair && !pair->parallel);
  QVERIFY(std::abs(pair->angleDeg - 90.0) < 1.0);
  QVERIFY2(dock_->selectionLabel()->text().contains(QStringLiteral("not parallel")),
           qPrintable(dock_->selectionLabel()->text()));
  dock_->table()->clearSelection();
  QCOMPARE(feature_->highlight()->pointCount(), std::size_t{0});
}

void PlanesWindowTest::colouringIsAViewMode() {
  dock_->table()->clearSelection();
  window_->colourAction(ColourMode::Height)->trigger();
  QCOMPARE(window_->view()->colourMode(), ColourMode::Height);
  // The layer's cloud was never edited: no plane ids, the same points.
  QVERIFY(!window_->view()->layerCloud(0)->has(kPlaneId));
  QCOMPARE(window_->view()->layerPointCount(0), cloud_.size());
  const double backToHeight = differingFraction(window_->view()->grabImage(), heightBefore_);
  window_->measure()->action(QStringLiteral("colourPlane"))->trigger();
  const double backToPlanes = differingFraction(window_->view()->grabImage(), byPlane_);
  qInfo("height again differs from before in %.5f of the pixels, planes again in %.5f",
        backToHeight, backToPlanes);
  QVERIFY(backToHeight < 0.001);
  QVERIFY(backToPlanes < 0.001);
  // The pictures for a person: into the room with the ceiling hidden, then two walls from
  // above.
  window_->view()->setClipAbove(2.0);
  QApplication::processEvents();  // the dock's layout for its new texts
  saveArtifact(window_->grab().toImage(), QStringLiteral("planes-coloured"));
  const Plane* south = nearest(PlaneClass::Wall, Eigen::Vector3d::UnitY(), 0.0);
  const Plane* north = nearest(PlaneClass::Wall, Eigen::Vector3d::UnitY(), truth("width"));
  clickRow(south->id);
  clickRow(north->id, Qt::ControlModifier);
  window_->view()->setViewDirection(ViewDirection::Top);
  QApplication::processEvents();
  saveArtifact(window_->grab().toImage(), QStringLiteral("planes-two-walls"));
  window_->view()->setClipAbove(std::nullopt);
  dock_->table()->clearSelection();
}

void PlanesWindowTest::exportWritesTheEnginesPlanesJson() {
  const QString path = scratch_.path() + QStringLiteral("/planes.json");
  const Status written = feature_->exportJson(path);
  QVERIFY2(written.ok(), written.ok() ? "" : written.error().message.c_str());
  QFile file(path);
  QVERIFY(file.open(QIODevice::ReadOnly));
  const std::string expected =
      segment::planesJson(engine_, cloud_.origin, cloud_.size(), dock_->settings());
  QCOMPARE(file.readAll().toStdString(), expected);
}

void PlanesWindowTest::cancelKeepsTheLastResult() {
  const segment::PlaneResult* before = feature_->result();
  QSignalSpy finished(feature_, &PlanesFeature::finished);
  QVERIFY(feature_->find().ok());
  QVERIFY(dock_->controls()->cancelButton()->isEnabled());
  QTest::mouseClick(dock_->controls()->cancelButton(), Qt::LeftButton);  // before it can end
  QVERIFY(finished.wait(240000));
  QVERIFY2(finished.takeFirst().at(0).toString().startsWith(QStringLiteral("Cancelled")),
           qPrintable(dock_->controls()->statusLabel()->text()));
  QCOMPARE(feature_->result(), before);
  QCOMPARE(dock_->table()->rowCount(), static_cast<int>(engine_.planes.size()));
  QVERIFY(dock_->controls()->startButton()->isEnabled());
}

void PlanesWindowTest::refusesMissingEmptyAndTinyLayers() {
  CloudView* view = window_->view();
  PointCloud tiny;
  tiny.origin = cloud_.origin;
  for (int i = 0; i < 10; ++i) tiny.positions.emplace_back(float(i), 0.0f, 0.0f);
  const int tinyLayer = view->addCloud(tiny);
  const int emptyLayer = view->addCloud(PointCloud{});
  view->setLayerVisible(0, false);
  auto refusal = [this](int layer) {
    dock_->refreshLayers();
    dock_->layerBox()->setCurrentIndex(dock_->layerBox()->findData(layer));
    const Status st = feature_->find();
    return st.ok() ? QString() : QString::fromStdString(st.error().message);
  };
  const QString tooFew = refusal(tinyLayer);
  QCOMPARE(tooFew,
           QStringLiteral("Layer %1 holds only 10 points; finding planes needs at least 100.")
               .arg(tinyLayer + 1));
  QCOMPARE(dock_->controls()->statusLabel()->text(), tooFew);
  QCOMPARE(refusal(emptyLayer), QStringLiteral("Layer %1 holds no points.").arg(emptyLayer + 1));
  view->setLayerVisible(tinyLayer, false);
  view->setLayerVisible(emptyLayer, false);
  QVERIFY(refusal(-1).startsWith(QStringLiteral("Open a point cloud first")));
  QVERIFY(!feature_->job()->busy());
  view->setLayerVisible(0, true);
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::PlanesWindowTest)
#include "PlanesWindowTest.moc"
