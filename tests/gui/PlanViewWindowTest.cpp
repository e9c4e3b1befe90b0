// Tools > Floor Plan… end to end (issue 14 item 8): the simulated lab-13m reference cloud
// (13.0 x 5.5 x 2.3 m, truth from engine/sim) is opened in the window, File > Export Model…
// extracts its plan and keeps it as lab.plan.json, and the Plan dock shows that plan: its
// walls, openings and room with its area text, read from the view's model. A wall's thickness
// is set and a door moved by clicking and the dock's buttons; the plan changes by exactly the
// engine's edits (plan.json text), Edit > Undo twice gives back the original text, Redo the
// edited one; a split, an added window and a dragged wall are the engine's edits too and
// Ctrl+Z undoes them; refused edits change nothing; Save Plan… writes the plan, it reads back
// the same and Export Model… exports it; a double click renames the room.
// Screenshots land in tests/gui/artifacts/plan_view*.png of the build folder.
#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <fstream>
#include <memory>
#include <sstream>

#include "ExportModelDriver.hpp"
#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "bim/PlanEdit.hpp"
#include "bim/PlanJson.hpp"
#include "window/JobControls.hpp"
#include "window/MainWindow.hpp"
#include "window/bim/ExportModelDialog.hpp"
#include "window/bim/ExportModelFeature.hpp"
#include "window/bim/PlanDock.hpp"
#include "window/bim/PlanFeature.hpp"
#include "window/bim/PlanView.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementStore.hpp"

namespace traverse::gui::test {

using Format = ExportModelDialog::Format;
using Pick = PlanView::Pick;

class PlanViewWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase() { window_.reset(); }
  void theViewHoldsTheExtractedPlan();
  void editsAreTheEnginesAndUndoGivesTheOriginalBack();
  void splitAndAddAreUndoneToo();
  void aSelectedWallIsDraggedAcross();
  void refusedEditsChangeNothing();
  void theSavedPlanReadsBackAndExports();

 private:
  std::pair<bool, QString> exportNow() { return exportAndWait(dialog_); }
  void clickAt(const Eigen::Vector2d& p);

  std::unique_ptr<MainWindow> window_;
  ExportModelDialog* dialog_ = nullptr;
  PlanDock* dock_ = nullptr;
  PlanView* view_ = nullptr;
  QTemporaryDir scratch_;
  std::string original_, edited_;
};

void PlanViewWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  auto lab = openLabReference(scratch_.path());
  QVERIFY2(lab.ok(), lab.ok() ? "" : lab.error().message.c_str());
  window_ = std::move(lab->window);
  window_->exportModel()->exportAction()->trigger();  // File > Export Model…, SVG only
  dialog_ = window_->exportModel()->dialog();
  QVERIFY(QTest::qWaitForWindowExposed(dialog_));
  dialog_->folderEdit()->setText(scratch_.path());
  dialog_->nameEdit()->setText(QStringLiteral("lab"));
  for (Format f :
       {Format::Ifc, Format::Dxf, Format::Obj, Format::Glb, Format::Stl, Format::Print}) {
    dialog_->formatBox(f)->setChecked(false);
  }
  dialog_->formatBox(Format::Svg)->setChecked(true);
  const auto [ok, summary] = exportNow();
  QVERIFY2(ok, qPrintable(summary));
  dialog_->hide();
  const QString kept = scratch_.path() + QStringLiteral("/lab.plan.json");
  QCOMPARE(window_->plan()->keptPlan(), kept);
  window_->plan()->planAction()->trigger();  // Tools > Floor Plan…
  dock_ = window_->plan()->dock();
  view_ = dock_->view();
  QVERIFY(dock_->isVisible());
  QCOMPARE(dock_->planPath(), kept);
  // Room for the drawing: the dock over most of the window.
  window_->resizeDocks({dock_}, {900}, Qt::Horizontal);
  QTest::qWait(200);
  view_->fitToPlan();
  std::ifstream in(kept.toStdString());
  std::stringstream text;
  text << in.rdbuf();
  original_ = text.str();
  QVERIFY(!original_.empty());
}

void PlanViewWindowTest::clickAt(const Eigen::Vector2d& p) {
  QTest::mouseClick(view_, Qt::LeftButton, Qt::NoModifier, view_->toPixel(p).toPoint());
}

void PlanViewWindowTest::theViewHoldsTheExtractedPlan() {
  const bim::FloorPlan& plan = view_->plan();
  QCOMPARE(bim::planToJson(plan), original_);
  // The extracted lab (ExportModelWindowTest's figures): the scene's 4 walls, a door and 3
  // windows (a fifth, the door's leaf behind its frame, was taken for a wall before), one
  // room of 71.4993 m2 (13.0 x 5.5 m inside), which the drawing states to the hundredth.
  QCOMPARE(plan.walls.size(), std::size_t{4});
  std::size_t doors = 0, windows = 0;
  for (const auto& w : plan.walls) {
    for (const auto& o : w.openings) {
      doors += o.kind == bim::Opening::Kind::Door;
      windows += o.kind == bim::Opening::Kind::Window;
    }
  }
  QCOMPARE(doors, std::size_t{1});
  QCOMPARE(windows, std::size_t{3});
  QCOMPARE(plan.rooms.size(), std::size_t{1});
  const QString label = PlanView::roomText(plan.rooms.front());
  qInfo().noquote() << "room label:" << label;
  QVERIFY2(label.endsWith(QStringLiteral(" 71.50 m²")), qPrintable(label));
  // The view draws the walls at a legible scale: the 13 m lab spans most of the view.
  qInfo() << "scale" << view_->pixelsPerMetre() << "px/m, view" << view_->size();
  QVERIFY(view_->pixelsPerMetre() * 13.0 > 0.5 * view_->width());
  saveArtifact(dock_->grab().toImage(), QStringLiteral("plan_view"));
  // A click on the room selects it.
  clickAt(plan.rooms.front().polygon.front() * 0.5 + plan.rooms.front().polygon[2] * 0.5);
  QCOMPARE(view_->selection().kind, Pick::Room);
}

void PlanViewWindowTest::editsAreTheEnginesAndUndoGivesTheOriginalBack() {
  QUndoStack* undo = window_->measure()->store()->undoStack();
  const int commands = undo->count();
  bim::FloorPlan expected = view_->plan();
  // The wall with the door: click it beside the door, set 0.25 m.
  std::size_t wall = 0, door = 0;
  for (std::size_t i = 0; i < expected.walls.size(); ++i) {
    for (std::size_t k = 0; k < expected.walls[i].openings.size(); ++k) {
      if (expected.walls[i].openings[k].kind == bim::Opening::Kind::Door) wall = i, door = k;
    }
  }
  const bim::Wall& w = expected.walls[wall];
  const bim::Opening o = w.openings[door];
  const double along = o.offset > 2.0 ? o.offset - 1.0 : o.offset + o.width + 1.0;
  clickAt(w.start + w.direction() * along);
  QCOMPARE(view_->selection().kind, Pick::Wall);
  QCOMPARE(view_->selection().wall, wall);
  QVERIFY(std::abs(w.thickness - 0.25) > 0.01);
  dock_->thicknessBox()->setValue(0.25);
  QTest::mouseClick(dock_->thicknessButton(), Qt::LeftButton);
  QVERIFY(bim::setWallThickness(expected, wall, 0.25).ok());
  QCOMPARE(bim::planToJson(view_->plan()), bim::planToJson(expected));
  QCOMPARE(view_->plan().walls[wall].thickness, 0.25);
  QVERIFY(!view_->plan().walls[wall].thicknessAssumed);
  // The door: click it, move it 0.5 m towards the wall's middle.
  const bim::Wall& now = view_->plan().walls[wall];
  clickAt(now.start + now.direction() * (o.offset + o.width / 2));
  QCOMPARE(view_->selection().kind, Pick::Opening);
  QCOMPARE(view_->selection().opening, door);
  const double to = o.offset + (o.offset > now.length() / 2 ? -0.5 : 0.5);
  dock_->offsetBox()->setValue(to);
  QTest::mouseClick(dock_->moveOpeningButton(), Qt::LeftButton);
  QVERIFY(bim::moveOpening(expected, wall, door, dock_->offsetBox()->value()).ok());
  edited_ = bim::planToJson(expected);
  QCOMPARE(bim::planToJson(view_->plan()), edited_);
  QCOMPARE(undo->count(), commands + 2);
  QVERIFY(dock_->modified());
  saveArtifact(dock_->grab().toImage(), QStringLiteral("plan_view_edited"));
  // Edit > Undo twice (Ctrl+Z): the plan as read, byte for byte; Redo twice: the edits again.
  auto* undoAction = window_->findChild<QAction*>(QStringLiteral("editUndo"));
  auto* redoAction = window_->findChild<QAction*>(QStringLiteral("editRedo"));
  QVERIFY(undoAction != nullptr && redoAction != nullptr);
  QCOMPARE(undoAction->shortcut(), QKeySequence(QKeySequence::Undo));
  undoAction->trigger();
  QCOMPARE(view_->plan().walls[wall].openings[door].offset, o.offset);
  QCOMPARE(view_->plan().walls[wall].thickness, 0.25);
  undoAction->trigger();
  QCOMPARE(bim::planToJson(view_->plan()), original_);
  QVERIFY(!dock_->modified());
  redoAction->trigger();
  redoAction->trigger();
  QCOMPARE(bim::planToJson(view_->plan()), edited_);
}

// A wall split where it was clicked and a window added on it: the engine's edits; both undone.
void PlanViewWindowTest::splitAndAddAreUndoneToo() {
  bim::FloorPlan expected = view_->plan();
  std::size_t wall = 0;  // the longest wall without openings
  double longest = 0;
  for (std::size_t i = 0; i < expected.walls.size(); ++i) {
    if (expected.walls[i].openings.empty() && expected.walls[i].length() > longest) {
      wall = i, longest = expected.walls[i].length();
    }
  }
  QVERIFY(longest > 3.0);
  const bim::Wall w = expected.walls[wall];
  clickAt(w.start + w.direction() * (0.4 * w.length()));
  QCOMPARE(view_->selection().kind, Pick::Wall);
  QCOMPARE(view_->selection().wall, wall);
  const double at = view_->selection().along;  // where the pixel landed on the plan
  QVERIFY(std::abs(at - 0.4 * w.length()) < 2.0 / view_->pixelsPerMetre());
  QTest::mouseClick(dock_->findChild<QPushButton*>(QStringLiteral("splitWall")), Qt::LeftButton);
  QVERIFY(bim::splitWall(expected, wall, at).ok());
  QCOMPARE(bim::planToJson(view_->plan()), bim::planToJson(expected));
  QCOMPARE(view_->plan().walls.size(), std::size_t{5});
  QCOMPARE(view_->plan().walls[wall].length() + view_->plan().walls[wall + 1].length(), w.length());
  // A window centred where the second part is clicked, 1.2 x 1.2 m on a 0.9 m sill.
  const bim::Wall part = view_->plan().walls[wall + 1];
  clickAt(part.start + part.direction() * (part.length() / 2));
  QCOMPARE(view_->selection().wall, wall + 1);
  const double centre = view_->selection().along;
  QTest::mouseClick(dock_->findChild<QPushButton*>(QStringLiteral("addWindow")), Qt::LeftButton);
  bim::Opening window;
  window.kind = bim::Opening::Kind::Window;
  window.offset = centre - 0.6, window.width = 1.2, window.height = 1.2, window.sill = 0.9;
  QVERIFY(bim::addOpening(expected, wall + 1, window).ok());
  QCOMPARE(bim::planToJson(view_->plan()), bim::planToJson(expected));
  saveArtifact(dock_->grab().toImage(), QStringLiteral("plan_view_split"));
  // Ctrl+Z twice in the window: back to the edited plan.
  window_->activateWindow();
  QVERIFY(QTest::qWaitForWindowActive(window_.get()));
  QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
  QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
  QCOMPARE(bim::planToJson(view_->plan()), edited_);
}

// Press on the selected wall, drag 40 px, release: the wall moves across by those pixels in
// whole centimetres, exactly as the engine's moveWall; Ctrl+Z takes it back.
void PlanViewWindowTest::aSelectedWallIsDraggedAcross() {
  bim::FloorPlan expected = view_->plan();
  std::size_t wall = 0;  // the longest wall without openings, as above
  double longest = 0;
  for (std::size_t i = 0; i < expected.walls.size(); ++i) {
    if (expected.walls[i].openings.empty() && expected.walls[i].length() > longest) {
      wall = i, longest = expected.walls[i].length();
    }
  }
  const bim::Wall w = expected.walls[wall];
  const Eigen::Vector2d at = w.start + w.direction() * (0.5 * w.length());
  clickAt(at);
  QCOMPARE(view_->selection().wall, wall);
  QSignalSpy dragged(view_, &PlanView::wallDragged);
  const QPoint from = view_->toPixel(at).toPoint();
  const Eigen::Vector2d n(-w.direction().y(), w.direction().x());
  const QPoint step(static_cast<int>(std::lround(n.x() * 10)),
                    static_cast<int>(std::lround(-n.y() * 10)));
  QTest::mousePress(view_, Qt::LeftButton, Qt::NoModifier, from);
  // QTest::mouseMove moves the cursor, which a widget under Xvfb is not told of while a
  // button is held: the moves a held button sends, sent as they come.
  for (int k = 1; k <= 4; ++k) {
    QMouseEvent move(QEvent::MouseMove, QPointF(from + step * k), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(view_, &move);
  }
  QTest::mouseRelease(view_, Qt::LeftButton, Qt::NoModifier, from + step * 4);
  QCOMPARE(dragged.size(), 1);
  const Eigen::Vector2d by(dragged.front().at(1).toDouble(), dragged.front().at(2).toDouble());
  qInfo() << "dragged" << by.x() << by.y() << "m";
  // 40 px at the view's scale, rounded to the centimetre.
  QVERIFY(std::abs(by.norm() - 40.0 / view_->pixelsPerMetre()) <= 0.0051);
  QVERIFY(std::abs(std::abs(by.dot(n)) - by.norm()) < 1e-12);  // across only
  QVERIFY(bim::moveWall(expected, wall, by).ok());
  QCOMPARE(bim::planToJson(view_->plan()), bim::planToJson(expected));
  QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
  QCOMPARE(bim::planToJson(view_->plan()), edited_);
}

void PlanViewWindowTest::refusedEditsChangeNothing() {
  QUndoStack* undo = window_->measure()->store()->undoStack();
  const int commands = undo->count();
  const std::string before = bim::planToJson(view_->plan());
  // The door onto its wall's end: outside the wall, refused with one sentence.
  std::size_t wall = 0, door = 0;
  const auto& walls = view_->plan().walls;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    for (std::size_t k = 0; k < walls[i].openings.size(); ++k) {
      if (walls[i].openings[k].kind == bim::Opening::Kind::Door) wall = i, door = k;
    }
  }
  PlanView::Selection s;
  s.kind = Pick::Opening, s.wall = wall, s.opening = door;
  view_->select(s);
  const Status refused = dock_->moveOpening(walls[wall].length() - 0.1);
  QVERIFY(!refused.ok());
  const QString said = dock_->statusLabel()->text();
  qInfo().noquote() << "refused:" << said;
  QVERIFY2(said.contains(QStringLiteral("inside the wall")) && !said.contains('\n'),
           qPrintable(said));
  QVERIFY(!dock_->renameRoom(0, QString()).ok());
  QCOMPARE(undo->count(), commands);
  QCOMPARE(bim::planToJson(view_->plan()), before);
}

void PlanViewWindowTest::theSavedPlanReadsBackAndExports() {
  const QString path = scratch_.path() + QStringLiteral("/edited.plan.json");
  QVERIFY(dock_->savePlan(path).ok());
  QVERIFY(!dock_->modified());
  auto read = bim::readPlanFile(path.toStdString());
  QVERIFY2(read.ok(), read.ok() ? "" : read.error().message.c_str());
  QCOMPARE(bim::planToJson(*read), edited_);
  QVERIFY(dock_->openPlan(path).ok());
  QCOMPARE(bim::planToJson(view_->plan()), edited_);
  // The edits of the plan shown before the reload no longer apply: an undo drops one.
  QUndoStack* undo = window_->measure()->store()->undoStack();
  const int commands = undo->count();
  QVERIFY(undo->canUndo());
  undo->undo();
  QCOMPARE(bim::planToJson(view_->plan()), edited_);
  QCOMPARE(undo->count(), commands - 1);
  // Export Model… now exports the saved plan: its SVG is not the original's.
  QCOMPARE(dialog_->planEdit()->text(), path);
  QVERIFY(dialog_->fromPlanButton()->isChecked());
  dialog_->nameEdit()->setText(QStringLiteral("edited"));
  const auto [ok, summary] = exportNow();
  QVERIFY2(ok, qPrintable(summary));
  const auto slurp = [](const QString& f) {
    std::ifstream in(f.toStdString());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string a = slurp(scratch_.path() + QStringLiteral("/lab.svg"));
  const std::string b = slurp(scratch_.path() + QStringLiteral("/edited.svg"));
  QVERIFY(!a.empty() && !b.empty());
  QVERIFY(a != b);
  // A double click on the room asks for its name (the dialog answered as a person would).
  bool asked = false;
  QTimer::singleShot(300, this, [&asked] {
    auto* ask = qobject_cast<QInputDialog*>(QApplication::activeModalWidget());
    if (ask == nullptr) return;
    asked = true;
    ask->setTextValue(QStringLiteral("Survey Lab"));
    ask->accept();
  });
  const auto& room = view_->plan().rooms.front();
  const QPoint inside = view_->toPixel(room.polygon[0] * 0.7 + room.polygon[2] * 0.3).toPoint();
  QTest::mouseDClick(view_, Qt::LeftButton, Qt::NoModifier, inside);
  QVERIFY(asked);
  QCOMPARE(view_->selection().kind, Pick::Room);
  QVERIFY(
      PlanView::roomText(view_->plan().rooms.front()).startsWith(QStringLiteral("Survey Lab 71.")));
  saveArtifact(dock_->grab().toImage(), QStringLiteral("plan_view_saved"));
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::PlanViewWindowTest)
#include "PlanViewWindowTest.moc"
