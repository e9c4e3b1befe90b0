// File > Export Model… end to end (issue 14 item 8): the simulated lab-13m reference cloud
// (13.0 x 5.5 x 2.3 m, truth from engine/sim) is opened in the window, and the dialog writes
// its floor plan, IFC4, DXF, SVG, GLB and 3-D print. The plan is the engine's on the same
// cloud (same walls, same room area), the IFC passes our check with the plan's walls and
// spaces, the GLB reads back through assimp with one mesh per element, the print is a closed
// solid; the written plan.json exported again gives the same SVG; bad input and Cancel give
// one sentence and write nothing new. The exported model is drawn over the cloud while the
// dialog's box is checked. Screenshots of the dialog and the view land in
// tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <memory>
#include <tuple>

#include "ExportModelDriver.hpp"
#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "bim/FloorPlan.hpp"
#include "bim/IfcCheck.hpp"
#include "bim/PlanJson.hpp"
#include "bim/PlanModel.hpp"
#include "mesh/MeshFile.hpp"
#include "window/JobControls.hpp"
#include "window/MainWindow.hpp"
#include "window/bim/ExportModelDialog.hpp"
#include "window/bim/ExportModelFeature.hpp"
#include "window/bim/ModelOverlay.hpp"
#include "window/CloudView.hpp"

namespace traverse::gui::test {

using Format = ExportModelDialog::Format;

class ExportModelWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase() { window_.reset(); }
  void layerExportIsTheEnginesPlanAndModel();
  void thePlanFileExportsTheSameSvg();
  void badInputAndCancelAreOneSentence();

 private:
  // Clicks Export and waits; the exported (true) or failed (false) signal's text.
  std::pair<bool, QString> exportNow() { return exportAndWait(dialog_); }
  void checkOnly(std::initializer_list<Format> formats);

  std::unique_ptr<MainWindow> window_;
  ExportModelDialog* dialog_ = nullptr;
  QTemporaryDir scratch_;
  PointCloud cloud_;
  QString svgSummary_;
};

void ExportModelWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  auto lab = openLabReference(scratch_.path());
  QVERIFY2(lab.ok(), lab.ok() ? "" : lab.error().message.c_str());
  cloud_ = std::move(lab->cloud);
  window_ = std::move(lab->window);
  QAction* action = window_->exportModel()->exportAction();
  QVERIFY(action->isEnabled());
  action->trigger();  // File > Export Model…
  dialog_ = window_->exportModel()->dialog();
  QVERIFY(QTest::qWaitForWindowExposed(dialog_));
  QCOMPARE(dialog_->fromLayerButton()->isChecked(), true);
  QVERIFY(dialog_->poseTreeEdit()->text().isEmpty());  // a plain cloud: no SLAM result
  dialog_->folderEdit()->setText(scratch_.path());
  dialog_->nameEdit()->setText(QStringLiteral("lab"));
}

void ExportModelWindowTest::checkOnly(std::initializer_list<Format> formats) {
  for (Format f : {Format::Ifc, Format::Dxf, Format::Svg, Format::Obj, Format::Glb, Format::Stl,
                   Format::Print}) {
    dialog_->formatBox(f)->setChecked(std::find(formats.begin(), formats.end(), f) != formats.end());
  }
}

void ExportModelWindowTest::layerExportIsTheEnginesPlanAndModel() {
  checkOnly({Format::Ifc, Format::Dxf, Format::Svg, Format::Glb, Format::Print});
  const QImage before = window_->view()->grabImage();
  const auto [ok, summary] = exportNow();
  QVERIFY2(ok, qPrintable(summary));
  qInfo().noquote() << summary;
  saveArtifact(dialog_->grab().toImage(), QStringLiteral("export_model_dialog"));
  const QString dir = scratch_.path();
  for (const char* name : {"lab.plan.json", "lab.ifc", "lab.dxf", "lab.svg", "lab.glb",
                           "lab.print.stl"}) {
    QVERIFY2(QFileInfo(dir + '/' + name).size() > 0, name);
    QVERIFY2(summary.contains(QLatin1String(name)), name);
  }
  // The plan is the engine's on the same cloud (no viewpoints: a plain cloud has none).
  auto engine = bim::extractFloorPlan(cloud_, {});
  QVERIFY2(engine.ok(), engine.ok() ? "" : engine.error().message.c_str());
  auto plan = bim::readPlanFile((dir + QStringLiteral("/lab.plan.json")).toStdString());
  QVERIFY2(plan.ok(), plan.ok() ? "" : plan.error().message.c_str());
  QCOMPARE(bim::planToJson(*plan), bim::planToJson(*engine));
  QCOMPARE(plan->rooms.size(), std::size_t{1});
  // The lab's inside is 13.0 x 5.5 m (71.5 m2): measured 71.5006 m2 on the reference (4 walls,
  // 1 door, 3 windows, 4 columns); bound 1 %, the room-area bound.
  qInfo() << "room area" << plan->rooms.front().area << "m2," << plan->walls.size() << "walls";
  QVERIFY(std::abs(plan->rooms.front().area - 71.5) < 0.01 * 71.5);
  // The IFC passes our check and holds the plan's walls and its room.
  auto check = bim::checkIfcFile((dir + QStringLiteral("/lab.ifc")).toStdString());
  QVERIFY2(check.ok(), check.ok() ? "" : check.error().message.c_str());
  QVERIFY2(check->ok(), check->errors.empty() ? "" : check->errors.front().c_str());
  QCOMPARE(check->counts["IFCWALL"], plan->walls.size());
  QCOMPARE(check->counts["IFCSPACE"], plan->rooms.size());
  // The GLB: one mesh per element of the plan's model, read back by assimp.
  auto meshes = bim::planMeshes(*plan);
  QVERIFY(meshes.ok());
  auto glb = mesh::readModel((dir + QStringLiteral("/lab.glb")).toStdString());
  QVERIFY2(glb.ok(), glb.ok() ? "" : glb.error().message.c_str());
  QCOMPARE(glb->size(), meshes->size());
  // The model is drawn over the cloud (its ceilings left out), and taken away with the box.
  std::size_t drawn = 0;
  for (const auto& m : *meshes) {
    if (m.name.rfind("Ceiling", 0) != 0) drawn += m.triangles.size();
  }
  const ModelOverlay& overlay = window_->exportModel()->model();
  QCOMPARE(overlay.triangleCount(), drawn);
  const QImage withModel = window_->view()->grabImage();
  saveArtifact(withModel, QStringLiteral("export_model_view"));
  const double changed = differingFraction(before, withModel);
  qInfo() << "the model changed" << changed * 100 << "% of the view's pixels";
  // Measured 6.7 % (the cloud's ceiling hides most of it from the default view); bound 3 %.
  QVERIFY2(changed > 0.03, "the model is drawn");
  dialog_->showModelBox()->setChecked(false);
  QCOMPARE(overlay.triangleCount(), std::size_t{0});
  QVERIFY(differingFraction(before, window_->view()->grabImage()) < 0.001);
  dialog_->showModelBox()->setChecked(true);
  QVERIFY(summary.contains(QStringLiteral("closed yes, self-intersections none, bounds a volume yes")));
  const int svgLine = summary.indexOf(QStringLiteral("lab.svg"));
  svgSummary_ = summary.mid(svgLine, summary.indexOf('\n', svgLine) - svgLine);
  QVERIFY(svgSummary_.contains(QStringLiteral("SVG at 1:100")));
}

void ExportModelWindowTest::thePlanFileExportsTheSameSvg() {
  QVERIFY(!svgSummary_.isEmpty());
  dialog_->fromPlanButton()->setChecked(true);
  dialog_->planEdit()->setText(scratch_.path() + QStringLiteral("/lab.plan.json"));
  dialog_->nameEdit()->setText(QStringLiteral("again"));
  checkOnly({Format::Svg});
  const auto [ok, summary] = exportNow();
  QVERIFY2(ok, qPrintable(summary));
  QCOMPARE(summary, QString(svgSummary_).replace(QStringLiteral("lab.svg"), QStringLiteral("again.svg")));
  QVERIFY(!QFileInfo::exists(scratch_.path() + QStringLiteral("/again.plan.json")));
  // The same plan as IFC2X3, chosen in the dialog: the 2X3 schema's walls, checked.
  dialog_->nameEdit()->setText(QStringLiteral("older"));
  dialog_->ifcSchemaBox()->setCurrentIndex(1);
  checkOnly({Format::Ifc});
  const auto [ok2x3, summary2x3] = exportNow();
  QVERIFY2(ok2x3, qPrintable(summary2x3));
  QVERIFY2(summary2x3.contains(QStringLiteral("IFC2X3: 4 walls")), qPrintable(summary2x3));
  auto check = bim::checkIfcFile((scratch_.path() + QStringLiteral("/older.ifc")).toStdString());
  QVERIFY(check.ok());
  QVERIFY2(check->ok(), check->errors.empty() ? "" : check->errors.front().c_str());
  QCOMPARE(check->counts["IFCWALLSTANDARDCASE"], std::size_t{4});
  dialog_->ifcSchemaBox()->setCurrentIndex(0);
  dialog_->fromLayerButton()->setChecked(true);
}

void ExportModelWindowTest::badInputAndCancelAreOneSentence() {
  const auto oneSentence = [](const QString& s) {
    return !s.isEmpty() && !s.contains('\n') && s.count(QStringLiteral(". ")) == 0;
  };
  dialog_->nameEdit()->setText(QStringLiteral("bad"));
  dialog_->folderEdit()->setText(scratch_.path() + QStringLiteral("/missing"));
  auto [ok, message] = exportNow();
  QVERIFY(!ok);
  QVERIFY2(message.contains(QStringLiteral("does not exist")) && oneSentence(message), qPrintable(message));
  dialog_->folderEdit()->setText(scratch_.path());
  checkOnly({});
  std::tie(ok, message) = exportNow();
  QVERIFY(!ok);
  QVERIFY2(message.contains(QStringLiteral("no file to export")) && oneSentence(message), qPrintable(message));
  dialog_->fromPlanButton()->setChecked(true);
  dialog_->planEdit()->setText(scratch_.path() + QStringLiteral("/lab.ply"));  // not a plan
  checkOnly({Format::Ifc});
  std::tie(ok, message) = exportNow();
  QVERIFY(!ok);
  QVERIFY2(oneSentence(message), qPrintable(message));
  QVERIFY(!QFileInfo::exists(scratch_.path() + QStringLiteral("/bad.ifc")));
  // Cancel while the plan is extracted: nothing of the export is written.
  dialog_->fromLayerButton()->setChecked(true);
  QSignalSpy failed(dialog_, &ExportModelDialog::failed);
  QTest::mouseClick(dialog_->controls()->startButton(), Qt::LeftButton);
  QVERIFY(dialog_->controls()->cancelButton()->isEnabled());
  QTest::mouseClick(dialog_->controls()->cancelButton(), Qt::LeftButton);
  QVERIFY(failed.wait(240000));
  QVERIFY2(failed.takeFirst().at(0).toString().startsWith(QStringLiteral("Cancelled")), "cancel");
  QVERIFY(!QFileInfo::exists(scratch_.path() + QStringLiteral("/bad.ifc")));
  QVERIFY(!QFileInfo::exists(scratch_.path() + QStringLiteral("/bad.plan.json")));
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::ExportModelWindowTest)
#include "ExportModelWindowTest.moc"
