// Tools > Compare… end to end (issue 13): the simulated lab-13m reference cloud is layer A;
// layer B is the same building with every point moved 5 cm along its surface normal (out of
// the room), so each point of B lies a known 5 cm from A's surface; layer C is A shifted by a
// known offset. Comparing B with A (model "plane") shows a mean distance of 5 cm, a histogram
// whose classes hold every point of B, and a colour bar spanning the distances' range; the
// numbers and stats.json are engine/compare's on the same clouds. Register first recovers C's
// offset with its RMSE. Screenshots land in tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidgetItem>
#include <cmath>
#include <memory>

#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "compare/CompareJson.hpp"
#include "filters/Normals.hpp"
#include "io/cloud/CloudFile.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/JobControls.hpp"
#include "window/LayersDock.hpp"
#include "window/MainWindow.hpp"
#include "window/compare/CompareDock.hpp"
#include "window/compare/CompareFeature.hpp"
#include "window/compare/HistogramChart.hpp"

namespace traverse::gui::test {

constexpr float kOffset = 0.05f;                  // [m] B's points off A's surface
const Eigen::Vector3d kShift(0.05, -0.03, 0.02);  // [m] C = A + kShift

class CompareWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase() { window_.reset(); }
  void offsetCloudShowsItsFiveCentimetres();
  void statsJsonIsTheEngines();
  void registerFirstRecoversAKnownShift();
  void refusesOneLayerTwice();

 private:
  QString compareFromTheDock();
  // What the layer's check box in the Layers dock does.
  void showLayer(int layer, bool visible) {
    window_->layers()->itemForLayer(layer)->setCheckState(0, visible ? Qt::Checked : Qt::Unchecked);
  }
  void choose(int reference, int compared, bool registerFirst, compare::DistanceModel model);

  std::unique_ptr<MainWindow> window_;
  CompareFeature* feature_ = nullptr;
  CompareDock* dock_ = nullptr;
  QTemporaryDir scratch_;
  PointCloud a_, b_, c_;  // as the window read them
};

void CompareWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  auto lab = simulateLabReference();
  QVERIFY2(lab.ok(), lab.ok() ? "" : lab.error().message.c_str());
  PointCloud a = std::move(lab->cloud);
  // B: the points whose normal is known, each moved kOffset along it (oriented away from the
  // cloud's centre: out of the room through walls, floor and ceiling).
  PointCloud withNormals = a;
  auto normals = filters::estimateNormals(withNormals, {});
  QVERIFY(normals.ok());
  PointCloud b;
  b.origin = a.origin;
  for (std::size_t i = 0; i < withNormals.size(); ++i) {
    const Eigen::Vector3f& n = withNormals.normal[i];
    if (n.squaredNorm() < 0.5f) continue;
    b.positions.push_back(a.positions[i] + kOffset * n);
  }
  PointCloud c = a;
  c.origin += kShift;
  const QString dir = scratch_.path();
  auto ra = writeAndRead(dir + QStringLiteral("/lab.ply"), a);
  auto rb = writeAndRead(dir + QStringLiteral("/lab-offset.ply"), b);
  auto rc = writeAndRead(dir + QStringLiteral("/lab-shifted.ply"), c);
  QVERIFY(ra.ok() && rb.ok() && rc.ok());
  a_ = std::move(*ra);
  b_ = std::move(*rb);
  c_ = std::move(*rc);
  qInfo("A %zu points; B %zu points moved %.0f mm along their normals; C shifted", a_.size(),
        b_.size(), kOffset * 1000.0);
  window_ = shownWindow();
  QVERIFY(window_ != nullptr);
  QVERIFY(openAndWait(*window_, {dir + QStringLiteral("/lab.ply"),
                                 dir + QStringLiteral("/lab-offset.ply"),
                                 dir + QStringLiteral("/lab-shifted.ply")}));
  QTRY_COMPARE_WITH_TIMEOUT(window_->view()->layerCount(), std::size_t{3}, 60000);
  feature_ = window_->compare();
  QVERIFY(feature_ != nullptr);
  dock_ = feature_->dock();
  feature_->compareAction()->trigger();
  QVERIFY(dock_->isVisible());
}

void CompareWindowTest::choose(int reference, int compared, bool registerFirst,
                               compare::DistanceModel model) {
  dock_->refreshLayers();
  dock_->referenceBox()->setCurrentIndex(dock_->referenceBox()->findData(reference));
  dock_->comparedBox()->setCurrentIndex(dock_->comparedBox()->findData(compared));
  dock_->registerBox()->setChecked(registerFirst);
  dock_->modelBox()->setCurrentIndex(dock_->modelBox()->findData(static_cast<int>(model)));
}

QString CompareWindowTest::compareFromTheDock() {
  QSignalSpy finished(feature_, &CompareFeature::finished);
  QTest::mouseClick(dock_->controls()->startButton(), Qt::LeftButton);
  if (finished.isEmpty() && !finished.wait(240000)) return QStringLiteral("(no answer)");
  return finished.takeFirst().at(0).toString();
}

void CompareWindowTest::offsetCloudShowsItsFiveCentimetres() {
  // Layers: 0 = A, 1 = B, 2 = C, in the order the files were given.
  QCOMPARE(window_->view()->layerPointCount(1), b_.size());
  showLayer(2, false);
  choose(0, 1, false, compare::DistanceModel::Plane);
  const QString status = compareFromTheDock();
  qInfo("%s", qPrintable(status));
  const CompareOutcome* outcome = feature_->outcome();
  QVERIFY2(outcome != nullptr, qPrintable(status));
  QCOMPARE(feature_->outcomeLayer(), 1);
  const compare::DistanceStats& s = outcome->report.stats;
  qInfo(
      "mean %.5f m, std %.5f m, median %.5f m, rms %.5f m, min %.5f, max %.5f; %zu points, "
      "%zu beyond",
      s.mean, s.std, s.median, s.rms, s.min, s.max, s.count, outcome->report.beyond);
  // The mean of a 5 cm offset: measured 0.04922 m, median 0.05000 m (points near an edge or a
  // corner lie nearer another face of A than their own); bounds 2 mm and 1 mm.
  QVERIFY(std::abs(s.mean - kOffset) < 0.002);
  QVERIFY(std::abs(s.median - kOffset) < 0.001);
  // Every point of B is in the histogram, on screen and in the statistics.
  QCOMPARE(outcome->report.beyond, std::size_t{0});
  QCOMPARE(s.count, b_.size());
  QCOMPARE(dock_->histogram()->totalCount(), b_.size());
  QCOMPARE(dock_->histogram()->bins().size(), std::size_t{100});
  // The colour bar spans the distances' range, and the distances are the engine's.
  compare::DistanceSettings ds;
  ds.model = compare::DistanceModel::Plane;
  auto engine = compare::cloudToCloud(a_, b_, ds);
  QVERIFY(engine.ok());
  QVERIFY(engine->distance == outcome->distance);
  float low = INFINITY, high = -INFINITY;
  for (const float d : engine->distance) {
    low = std::min(low, d);
    high = std::max(high, d);
  }
  const auto bar = window_->view()->colourBarRange();
  QVERIFY(bar.has_value());
  qInfo("colour bar %.5f .. %.5f m, distances %.5f .. %.5f m", bar->first, bar->second, low, high);
  QCOMPARE(bar->first, double(low));
  QCOMPARE(bar->second, double(high));
  QCOMPARE(window_->view()->colourMode(), ColourMode::Distance);
  QVERIFY(feature_->colourAction()->isChecked());
  QVERIFY(dock_->statsLabel()->text().contains(QStringLiteral("mean ") + distanceText(s.mean)));
  QVERIFY(!window_->view()->layerCloud(1)->has(kScalar));  // a view mode: B is untouched
  showLayer(0, false);  // B alone, coloured by distance, the ceiling hidden to look in
  window_->view()->setClipAbove(2.0);
  QApplication::processEvents();  // the dock's layout for its new texts
  saveArtifact(window_->grab().toImage(), QStringLiteral("compare-distances"));
  window_->view()->setClipAbove(std::nullopt);
  showLayer(0, true);
}

void CompareWindowTest::statsJsonIsTheEngines() {
  const QString path = scratch_.path() + QStringLiteral("/stats.json");
  const Status written = feature_->saveJson(path);
  QVERIFY2(written.ok(), written.ok() ? "" : written.error().message.c_str());
  compare::DistanceSettings ds;
  ds.model = compare::DistanceModel::Plane;
  auto d = compare::cloudToCloud(a_, b_, ds);
  auto s = compare::distanceStatistics(d->distance);
  QVERIFY(s.ok());
  compare::CompareReport report;
  report.a = "layer 1";
  report.b = "layer 2";
  report.model = ds.model;
  report.beyond = d->beyond;
  report.modelFallbacks = d->modelFallbacks;
  report.stats = *s;
  QFile file(path);
  QVERIFY(file.open(QIODevice::ReadOnly));
  QCOMPARE(file.readAll().toStdString(), compare::compareJson(report));
}

void CompareWindowTest::registerFirstRecoversAKnownShift() {
  showLayer(1, false);
  showLayer(2, true);
  choose(0, 2, true, compare::DistanceModel::Nearest);
  const QString status = compareFromTheDock();
  qInfo("%s", qPrintable(status));
  const CompareOutcome* outcome = feature_->outcome();
  QVERIFY(outcome != nullptr && outcome->report.registration.has_value());
  QCOMPARE(feature_->outcomeLayer(), 2);
  const compare::Registration& r = *outcome->report.registration;
  const Eigen::Vector3d t = r.T_a_b.translation();
  const double angle = Eigen::AngleAxisd(r.T_a_b.linear()).angle() * 180 / M_PI;
  qInfo(
      "T_a_b translation (%.4f %.4f %.4f) m for (%.4f %.4f %.4f), rotation %.4f deg, "
      "rmse %.4f m; mean distance after it %.5f m",
      t.x(), t.y(), t.z(), -kShift.x(), -kShift.y(), -kShift.z(), angle, r.rmse,
      outcome->report.stats.mean);
  // Bounds: 5 mm and 0.1 deg, the registration's own test bounds on lab clouds.
  QVERIFY((t + kShift).norm() < 0.005);
  QVERIFY(angle < 0.1);
  QVERIFY(r.rmse < 0.01);
  QVERIFY(outcome->report.stats.mean < 0.01);
  QVERIFY2(
      dock_->registrationLabel()->text().contains(QStringLiteral("RMSE ") + distanceText(r.rmse)),
      qPrintable(dock_->registrationLabel()->text()));
  QVERIFY(dock_->registrationLabel()->text().contains(QStringLiteral("translation (%1, %2, %3) m")
                                                          .arg(t.x(), 0, 'f', 4)
                                                          .arg(t.y(), 0, 'f', 4)
                                                          .arg(t.z(), 0, 'f', 4)));
  QCOMPARE(dock_->histogram()->totalCount(), c_.size());
  QApplication::processEvents();
  saveArtifact(dock_->grab().toImage(), QStringLiteral("compare-registered-dock"));
}

void CompareWindowTest::refusesOneLayerTwice() {
  const CompareOutcome* before = feature_->outcome();
  choose(0, 0, false, compare::DistanceModel::Nearest);
  const Status st = feature_->start();
  QVERIFY(!st.ok());
  QCOMPARE(QString::fromStdString(st.error().message),
           QStringLiteral(
               "Choose two different layers: the reference A and the compared B are the same."));
  QCOMPARE(dock_->controls()->statusLabel()->text(), QString::fromStdString(st.error().message));
  // A cancelled comparison keeps the last result.
  choose(0, 2, false, compare::DistanceModel::Nearest);
  QSignalSpy finished(feature_, &CompareFeature::finished);
  QVERIFY(feature_->start().ok());
  QTest::mouseClick(dock_->controls()->cancelButton(), Qt::LeftButton);  // before it can end
  QVERIFY(finished.wait(240000));
  QVERIFY(finished.takeFirst().at(0).toString().startsWith(QStringLiteral("Cancelled")));
  QCOMPARE(feature_->outcome(), before);
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::CompareWindowTest)
#include "CompareWindowTest.moc"
