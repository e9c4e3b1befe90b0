// Measuring and sections in the window, end to end on a simulated building with known truth:
// the reference cloud of seed 003's lab (lab-13m, 13.0 x 5.5 x 2.3 m) is simulated once,
// written as gt_cloud.ply and opened through the window's loader. Picks are real mouse
// clicks on the VTK widget at the screen positions of truth.json's dimension ends (VTK's
// world-to-display transform), so they go through the tool's event filter and the view's
// ray picking. Screenshots land in tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QApplication>
#include <QFile>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QSettings>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTextStream>
#include <memory>

#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "io/cloud/CloudFile.hpp"
#include "sim/Simulator.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/Window.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasureTool.hpp"
#include "window/measure/MeasurementStore.hpp"
#include "window/measure/MeasurementsDock.hpp"
#include "window/measure/SectionDock.hpp"
#include "window/measure/SectionRunner.hpp"
#include "window/measure/SectionView.hpp"

namespace traverse::gui::test {
namespace {

constexpr double kCentimetre = 0.01;

struct Lab {
  QString cloudPath;
  std::size_t points = 0;
  std::vector<sim::MeasuredDimension> truth;
  const sim::MeasuredDimension& dimension(const std::string& name) const {
    for (const auto& d : truth) {
      if (d.truth.name == name) return d;
    }
    qFatal("truth has no dimension %s", name.c_str());
  }
};

// The lab's reference cloud and truth (no bag: the walk and the reference are enough).
Status simulateLab(const QString& dir, Lab& lab) {
  auto reference = simulateLabReference();
  if (!reference) return reference.error();
  lab.cloudPath = dir + QStringLiteral("/gt_cloud.ply");
  TRAVERSE_TRY(writeCloudFile(lab.cloudPath.toStdString(), reference->cloud));
  lab.points = reference->cloud.size();
  lab.truth = std::move(reference->truth);
  return {};
}

QString readAll(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(file.readAll());
}

}  // namespace

class MeasureWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase();
  void distanceByTwoPicksMatchesTruth();
  void undoRedoAndRename();
  void heightDifferenceAndCsv();
  void polylineByFourPicksMatchesTruth();
  void savedListLoadsBack();
  void horizontalSectionWidthMatchesTruth();
  void sectionExportsHoldWallsAndPoints();
  void sectionCanBeCancelled();
  void verticalSectionAlongDrawnLine();
  void viewingOptionsChangeTheImage();

 private:
  QPoint screenPoint(const Eigen::Vector3d& world) const;
  void click(const Eigen::Vector3d& world);
  void clickSection(const Eigen::Vector2d& uv);
  void lookIntoTheRoom();
  void shot(const QString& name) { saveArtifact(window_->grab().toImage(), name); }
  Status waitForSection();

  std::unique_ptr<MainWindow> window_;
  MeasureFeature* feature_ = nullptr;
  QTemporaryDir scratch_;
  Lab lab_;
};

void MeasureWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  const Status simulated = simulateLab(scratch_.path(), lab_);
  QVERIFY2(simulated.ok(), simulated.ok() ? "" : simulated.error().message.c_str());
  qInfo("lab-13m reference: %zu points", lab_.points);
  window_ = shownWindow();
  QVERIFY(window_ != nullptr);
  QApplication::setActiveWindow(window_.get());  // the menus' shortcuts reach it (no WM)
  QCOMPARE(QApplication::activeWindow(), window_.get());
  feature_ = window_->findChild<MeasureFeature*>();
  QVERIFY(feature_ != nullptr);
  QVERIFY(openAndWait(*window_, {lab_.cloudPath}));
  QCOMPARE(window_->view()->layerCount(), std::size_t{1});
  QCOMPARE(window_->view()->layerPointCount(0), lab_.points);
  lookIntoTheRoom();
}

void MeasureWindowTest::cleanupTestCase() { window_.reset(); }

// The iso view from outside, with the ceiling hidden (what View > Hide Points Above does):
// the far wall and the floor are in sight, the near wall is seen from behind.
void MeasureWindowTest::lookIntoTheRoom() {
  window_->view()->setClipAbove(2.0);
  window_->view()->setViewDirection(ViewDirection::Iso);
  QTest::qWait(50);
}

QPoint MeasureWindowTest::screenPoint(const Eigen::Vector3d& world) const {
  const auto p = window_->view()->worldToWidget(world);
  if (!p) return {-1, -1};
  return p->toPoint();
}

void MeasureWindowTest::click(const Eigen::Vector3d& world) {
  const QPoint at = screenPoint(world);
  QWidget* target = window_->view()->renderWidget();
  QVERIFY2(target->rect().contains(at), "the point is off screen");
  QTest::mouseClick(target, Qt::LeftButton, Qt::NoModifier, at);
  QTest::qWait(20);
}

void MeasureWindowTest::clickSection(const Eigen::Vector2d& uv) {
  SectionView* view = feature_->sectionDock()->view();
  const QPoint at = view->toWidget(uv).toPoint();
  QVERIFY2(view->rect().contains(at), "the section point is off the drawing");
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
  QTest::qWait(20);
}

void MeasureWindowTest::distanceByTwoPicksMatchesTruth() {
  const auto& width = lab_.dimension("width");
  QVERIFY(width.complete);
  feature_->action(QStringLiteral("measureDistance"))->trigger();
  QCOMPARE(feature_->tool()->mode(), MeasureTool::Mode::Distance);
  click(width.from);
  QCOMPARE(feature_->tool()->pending().size(), std::size_t{1});
  shot(QStringLiteral("measure_first_pick"));
  click(width.to);
  const auto& list = feature_->store()->list();
  QCOMPARE(list.size(), std::size_t{1});
  const auto& m = list.at(0);
  QCOMPARE(m.kind, measure::MeasurementKind::Distance);
  {
    const QPointF a = *window_->view()->worldToWidget(width.from);
    const QPointF b = *window_->view()->worldToWidget(m.points[0]);
    qInfo("click at %.1f %.1f, pick shows at %.1f %.1f; widget %d x %d", a.x(), a.y(), b.x(), b.y(),
          window_->view()->renderWidget()->width(), window_->view()->renderWidget()->height());
  }
  qInfo("picks (%.3f %.3f %.3f) and (%.3f %.3f %.3f)", m.points[0].x(), m.points[0].y(),
        m.points[0].z(), m.points[1].x(), m.points[1].y(), m.points[1].z());
  // The picks snapped to cloud points on the right walls, within about two pixels of the
  // clicked truth ends (a pixel spans ~7 cm of the lab here).
  QVERIFY(std::abs(m.points[0].y() - width.from.y()) < 0.005);
  QVERIFY(std::abs(m.points[1].y() - width.to.y()) < 0.005);
  QVERIFY((m.points[0] - width.from).norm() < 0.15);
  QVERIFY((m.points[1] - width.to).norm() < 0.15);
  qInfo("width by two picks: %.4f m (truth %.4f m)", m.value, width.measured);
  QVERIFY(std::abs(m.value - width.measured) < kCentimetre);
  QCOMPARE(feature_->measurementsDock()->table()->rowCount(), 1);
  QVERIFY(feature_->measurementsDock()->table()->item(0, 2)->text().startsWith(
      QString::number(m.value, 'f', 3)));
  shot(QStringLiteral("measure_distance_done"));
}

void MeasureWindowTest::undoRedoAndRename() {
  auto* store = feature_->store();
  QCOMPARE(store->list().size(), std::size_t{1});
  const double value = store->list().at(0).value;
  feature_->action(QStringLiteral("editUndo"))->trigger();
  QCOMPARE(store->list().size(), std::size_t{0});
  QCOMPARE(feature_->measurementsDock()->table()->rowCount(), 0);
  shot(QStringLiteral("measure_after_undo"));
  QTest::keySequence(window_.get(), QKeySequence::Redo);  // the Edit menu's shortcut
  QCOMPARE(store->list().size(), std::size_t{1});
  QCOMPARE(store->list().at(0).value, value);
  shot(QStringLiteral("measure_after_redo"));
  // The name is edited in the dock's table; the rename is one undo step.
  feature_->measurementsDock()->table()->item(0, 0)->setText(QStringLiteral("Lab width"));
  QCOMPARE(store->list().at(0).name, std::string("Lab width"));
  QTest::keySequence(window_.get(), QKeySequence::Undo);
  QCOMPARE(store->list().at(0).name, std::string("Distance 1"));
  QTest::keySequence(window_.get(), QKeySequence::Redo);
  QCOMPARE(store->list().at(0).name, std::string("Lab width"));
  QCOMPARE(feature_->measurementsDock()->table()->item(0, 0)->text(), QStringLiteral("Lab width"));
}

void MeasureWindowTest::heightDifferenceAndCsv() {
  // From the floor in the room's middle up to the far wall at the width's 1.5 m.
  const Eigen::Vector3d floor(6.5, 2.75, 0.0);
  const auto& width = lab_.dimension("width");
  feature_->action(QStringLiteral("measureHeight"))->trigger();
  click(floor);
  click(width.to);
  auto* store = feature_->store();
  QCOMPARE(store->list().size(), std::size_t{2});
  const auto& h = store->list().at(1);
  QCOMPARE(h.kind, measure::MeasurementKind::HeightDifference);
  QVERIFY(std::abs(h.points[0].z()) < 0.005);  // snapped onto the floor
  QCOMPARE(h.value, h.points[1].z() - h.points[0].z());
  QVERIFY(std::abs(h.value - 1.5) < 0.15);  // the wall pick is within ~2 px of z = 1.5 m
  shot(QStringLiteral("measure_height_difference"));
  const QString csv = scratch_.filePath(QStringLiteral("measurements.csv"));
  const Status exported = store->exportCsv(csv);
  QVERIFY2(exported.ok(), exported.ok() ? "" : exported.error().message.c_str());
  const QStringList lines = readAll(csv).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
  QCOMPARE(lines.size(), 3);  // header and two rows
  QVERIFY(lines[0].startsWith(QStringLiteral("name,kind,value,unit,points")));
  const QStringList first = lines[1].split(QLatin1Char(','));
  QCOMPARE(first[0], QStringLiteral("Lab width"));
  QCOMPARE(first[1], QStringLiteral("distance"));
  QVERIFY(std::abs(first[2].toDouble() - width.measured) < kCentimetre);
  QCOMPARE(first[4], QStringLiteral("2"));
  QVERIFY(std::abs(first[6].toDouble() - width.from.y()) < 0.005);  // y1 on the near wall
  const QStringList second = lines[2].split(QLatin1Char(','));
  QCOMPARE(second[1], QStringLiteral("height-difference"));
  QVERIFY(std::abs(second[2].toDouble() - h.value) < 1e-6);
}

// A polyline zig-zagging across the room at x = 3 (near wall, far wall, near, far), closed by
// Enter: its length is three times truth's width there.
void MeasureWindowTest::polylineByFourPicksMatchesTruth() {
  const auto& width = lab_.dimension("width");
  auto* store = feature_->store();
  const std::size_t before = store->list().size();
  feature_->action(QStringLiteral("measurePolyline"))->trigger();
  QCOMPARE(feature_->tool()->mode(), MeasureTool::Mode::Polyline);
  for (const Eigen::Vector3d& at : {width.from, width.to, width.from, width.to}) click(at);
  QCOMPARE(feature_->tool()->pending().size(), std::size_t{4});
  QCOMPARE(store->list().size(), before);  // open until finished
  shot(QStringLiteral("measure_polyline_pending"));
  QTest::keyClick(window_->view()->renderWidget(), Qt::Key_Return);
  QCOMPARE(store->list().size(), before + 1);
  const auto& m = store->list().items().back();
  QCOMPARE(m.kind, measure::MeasurementKind::Polyline);
  QCOMPARE(m.points.size(), std::size_t{4});
  double sum = 0.0;
  for (std::size_t i = 1; i < m.points.size(); ++i) sum += (m.points[i] - m.points[i - 1]).norm();
  QVERIFY(std::abs(m.value - sum) < 1e-9);
  qInfo("polyline by four picks: %.4f m (truth %.4f m)", m.value, 3.0 * width.measured);
  QVERIFY(std::abs(m.value - 3.0 * width.measured) < kCentimetre);
  shot(QStringLiteral("measure_polyline_done"));
  feature_->action(QStringLiteral("editUndo"))->trigger();  // the later tests count from here
  QCOMPARE(store->list().size(), before);
}

void MeasureWindowTest::savedListLoadsBack() {
  auto* store = feature_->store();
  const auto before = store->list().items();
  const QString path = scratch_.filePath(QStringLiteral("measurements.json"));
  const Status saved = store->save(path);
  QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().message.c_str());
  auto* table = feature_->measurementsDock()->table();
  table->selectRow(0);
  feature_->measurementsDock()->deleteSelected();
  QCOMPARE(store->list().size(), before.size() - 1);
  const Status loaded = store->load(path);
  QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message.c_str());
  QCOMPARE(store->list().size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    QCOMPARE(store->list().at(i).name, before[i].name);
    QVERIFY(std::abs(store->list().at(i).value - before[i].value) < 1e-9);
  }
  QVERIFY(!feature_->action(QStringLiteral("editUndo"))->isEnabled());  // a fresh history
  // A broken file is refused with the engine's message naming it; the list stays.
  const QString broken = scratch_.filePath(QStringLiteral("broken.json"));
  QFile file(broken);
  QVERIFY(file.open(QIODevice::WriteOnly));
  file.write("{\"version\": 1, \"measurements\": [{\"name\": ");
  file.close();
  const Status refused = store->load(broken);
  QVERIFY(!refused.ok());
  QVERIFY2(QString::fromStdString(refused.error().message).contains(QStringLiteral("broken.json")),
           refused.error().message.c_str());
  QCOMPARE(store->list().size(), before.size());
}

// The section is cut on a worker: waits for sectionFinished and returns its status.
Status MeasureWindowTest::waitForSection() {
  QSignalSpy finished(feature_, &MeasureFeature::sectionFinished);
  if (!finished.wait(60000)) return Error::invalid("the section did not finish within 60 s");
  return qvariant_cast<Status>(finished.front().front());
}

void MeasureWindowTest::horizontalSectionWidthMatchesTruth() {
  const Status started = feature_->makeHorizontalSection(1.5, 0.1);
  QVERIFY2(started.ok(), started.ok() ? "" : started.error().message.c_str());
  QVERIFY(feature_->sectionRunner()->busy());  // off the UI thread
  const Status made = waitForSection();
  QVERIFY2(made.ok(), made.ok() ? "" : made.error().message.c_str());
  SectionDock* dock = feature_->sectionDock();
  QVERIFY(dock->isVisible());
  const measure::Section* section = dock->view()->section();
  QVERIFY(section != nullptr);
  QCOMPARE(section->kind, measure::SectionKind::Horizontal);
  QVERIFY(section->size() > 1000);
  QVERIFY(dock->view()->walls().size() >= 4);
  QVERIFY(dock->summary().contains(QStringLiteral("z = 1.50 ± 0.10 m")));
  QTest::qWait(50);
  // Two clicks on the walls where truth measures the width (x = 3.0).
  const auto& width = lab_.dimension("width");
  const std::size_t before = feature_->store()->list().size();
  clickSection(width.from.head<2>() + Eigen::Vector2d(0, 0.02));
  clickSection(width.to.head<2>() - Eigen::Vector2d(0, 0.02));
  QCOMPARE(dock->view()->distances().size(), std::size_t{1});
  const double measured = dock->view()->distances().front().distance;
  qInfo("width on the section: %.4f m (truth %.4f m)", measured, width.measured);
  QVERIFY(std::abs(measured - width.measured) < kCentimetre);
  QCOMPARE(feature_->store()->list().size(), before + 1);
  const auto& wall = feature_->store()->list().items().back();
  QCOMPARE(wall.kind, measure::MeasurementKind::WallToWall);
  QCOMPARE(wall.value, measured);
  // The length too, on the end walls.
  const auto& length = lab_.dimension("length");
  clickSection(length.from.head<2>() + Eigen::Vector2d(0.02, 0));
  clickSection(length.to.head<2>() - Eigen::Vector2d(0.02, 0));
  QCOMPARE(dock->view()->distances().size(), std::size_t{2});
  const double lengthMeasured = dock->view()->distances().back().distance;
  qInfo("length on the section: %.4f m (truth %.4f m)", lengthMeasured, length.measured);
  QVERIFY(std::abs(lengthMeasured - length.measured) < kCentimetre);
  shot(QStringLiteral("section_horizontal_widths"));
  saveArtifact(dock->view()->grab().toImage(), QStringLiteral("section_horizontal_view"));
}

void MeasureWindowTest::sectionExportsHoldWallsAndPoints() {
  SectionDock* dock = feature_->sectionDock();
  const measure::Section* section = dock->view()->section();
  QVERIFY(section != nullptr);
  const std::size_t walls = dock->view()->walls().size();
  const QString dxf = scratch_.filePath(QStringLiteral("section.dxf"));
  const auto dxfWritten = dock->exportTo(dxf);
  QVERIFY2(dxfWritten.ok(), dxfWritten.ok() ? "" : dxfWritten.error().message.c_str());
  QCOMPARE(dxfWritten->walls, walls);
  const QString dxfText = readAll(dxf);
  QVERIFY(dxfText.contains(QStringLiteral("AC1009")));
  QCOMPARE(static_cast<std::size_t>(dxfText.count(QRegularExpression(QStringLiteral("\n\\s*LINE\r?\n")))),
           walls);
  QVERIFY(static_cast<std::size_t>(dxfText.count(QRegularExpression(QStringLiteral("\n\\s*POINT\r?\n")))) ==
          dxfWritten->points);
  const QString svg = scratch_.filePath(QStringLiteral("section.svg"));
  const auto svgWritten = dock->exportTo(svg);
  QVERIFY2(svgWritten.ok(), svgWritten.ok() ? "" : svgWritten.error().message.c_str());
  const QString svgText = readAll(svg);
  QVERIFY(svgText.contains(QStringLiteral("<g id=\"walls\"")));
  QVERIFY(static_cast<std::size_t>(svgText.count(QStringLiteral("<circle"))) == svgWritten->points);
  const QString ply = scratch_.filePath(QStringLiteral("section.ply"));
  const auto plyWritten = dock->exportTo(ply);
  QVERIFY2(plyWritten.ok(), plyWritten.ok() ? "" : plyWritten.error().message.c_str());
  auto cloud = readCloudFile(ply.toStdString());
  QVERIFY2(cloud.ok(), cloud.ok() ? "" : cloud.error().message.c_str());
  QCOMPARE(cloud->size(), section->size());
  for (std::size_t i = 0; i < cloud->size(); i += 97) {
    QVERIFY(std::abs(cloud->world(i).z() - 1.5) <= 0.1 + 1e-4);  // inside the slice
  }
  const auto bad = dock->exportTo(scratch_.filePath(QStringLiteral("section.doc")));
  QVERIFY(!bad.ok());
}

// Cancel on the progress dialog: the job stops, the dock keeps the section it had, no error.
void MeasureWindowTest::sectionCanBeCancelled() {
  SectionDock* dock = feature_->sectionDock();
  const measure::Section* shown = dock->view()->section();
  QVERIFY(shown != nullptr);
  const QString summary = dock->summary();
  QSignalSpy finished(feature_, &MeasureFeature::sectionFinished);
  QVERIFY(feature_->makeHorizontalSection(1.0, 0.2).ok());
  QVERIFY(!feature_->makeHorizontalSection(1.0, 0.2).ok());  // one at a time
  auto* progress = window_->findChild<QProgressDialog*>(QStringLiteral("sectionProgress"));
  QVERIFY(progress != nullptr);
  auto* cancel = progress->findChild<QPushButton*>();
  QVERIFY(cancel != nullptr);
  cancel->click();  // what the user's click does
  QVERIFY(finished.wait(60000));
  const Status status = qvariant_cast<Status>(finished.front().front());
  QVERIFY(!status.ok());
  QCOMPARE(status.error().kind, ErrorKind::Cancelled);
  QVERIFY(!feature_->sectionRunner()->busy());
  QCOMPARE(dock->view()->section(), shown);
  QCOMPARE(dock->summary(), summary);
  QVERIFY(window_->findChild<QMessageBox*>() == nullptr);
  QVERIFY(!progress->isVisible());
  // The next section runs normally after a cancel.
  QVERIFY(feature_->makeHorizontalSection(1.5, 0.1).ok());
  const Status again = waitForSection();
  QVERIFY2(again.ok(), again.ok() ? "" : again.error().message.c_str());
  QVERIFY(dock->view()->section() != shown);
}

void MeasureWindowTest::verticalSectionAlongDrawnLine() {
  // The line across the room where truth measures the width, picked on both long walls.
  const auto& width = lab_.dimension("width");
  const auto& height = lab_.dimension("height");
  feature_->tool()->setMode(MeasureTool::Mode::SectionLine);
  click(width.from);
  QSignalSpy finished(feature_, &MeasureFeature::sectionFinished);
  click(width.to);
  QCOMPARE(feature_->tool()->mode(), MeasureTool::Mode::None);
  QVERIFY(finished.count() == 1 || finished.wait(60000));
  QVERIFY(qvariant_cast<Status>(finished.front().front()).ok());
  SectionDock* dock = feature_->sectionDock();
  const measure::Section* section = dock->view()->section();
  QVERIFY(section != nullptr);
  QCOMPARE(section->kind, measure::SectionKind::Vertical);
  QVERIFY(dock->view()->walls().size() >= 3);  // floor, ceiling and the two walls
  QTest::qWait(50);
  // Floor to ceiling on the drawing (along, z): truth's height at the same place.
  const double along = (Eigen::Vector2d(3.0, 2.75) - section->polyline.front()).norm();
  clickSection({along, height.from.z() + 0.02});
  clickSection({along, height.to.z() - 0.02});
  QCOMPARE(dock->view()->distances().size(), std::size_t{1});
  const double measured = dock->view()->distances().front().distance;
  qInfo("height on the vertical section: %.4f m (truth %.4f m)", measured, height.measured);
  QVERIFY(std::abs(measured - height.measured) < kCentimetre);
  shot(QStringLiteral("section_vertical_height"));
}

void MeasureWindowTest::viewingOptionsChangeTheImage() {
  CloudView* view = window_->view();
  const QImage plain = view->grabImage();
  QAction* label = feature_->action(QStringLiteral("colourLabel"));
  QVERIFY(label->isEnabled());  // the reference cloud carries surface classes
  label->trigger();
  QCOMPARE(view->colourMode(), ColourMode::Label);
  const QImage byLabel = view->grabImage();
  QVERIFY(differingFraction(plain, byLabel) > 0.01);
  saveArtifact(byLabel, QStringLiteral("view_colour_label"));
  feature_->action(QStringLiteral("viewEdl"))->trigger();
  QVERIFY(view->eyeDomeLighting());
  const QImage shaded = view->grabImage();
  QVERIFY(differingFraction(byLabel, shaded) > 0.01);
  QVERIFY(nonBackgroundFraction(shaded, CloudView::backgroundColour()) > 0.05);
  saveArtifact(shaded, QStringLiteral("view_edl"));
  feature_->action(QStringLiteral("viewEdl"))->trigger();
  feature_->action(QStringLiteral("pointSize6"))->trigger();
  QCOMPARE(view->pointSize(), 6.0f);
  QVERIFY(nonBackgroundFraction(view->grabImage(), CloudView::backgroundColour()) >
          nonBackgroundFraction(byLabel, CloudView::backgroundColour()));
  feature_->action(QStringLiteral("pointSize0"))->trigger();
  // Level of detail: while the camera moves a subset is drawn, all points once it stops.
  view->setLodThreshold(100000);  // applies to clouds added from now on
  view->removeAll();
  PointCloud cloud = *readCloudFile(lab_.cloudPath.toStdString());
  view->addCloud(cloud);
  QCOMPARE(view->drawnPointCount(), cloud.size());
  view->setInteracting(true);
  QCOMPARE(view->drawnPointCount(), std::size_t{100000});
  view->setInteracting(false);
  QCOMPARE(view->drawnPointCount(), cloud.size());
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::MeasureWindowTest)

#include "MeasureWindowTest.moc"
