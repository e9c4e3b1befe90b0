#include "PlanDock.hpp"

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QPointer>
#include <QPushButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include "PlanView.hpp"
#include "bim/PlanEdit.hpp"
#include "bim/PlanJson.hpp"
#include "core/AtomicFile.hpp"

namespace traverse::gui {
namespace {

// One plan edit: redo shows the plan after it, undo the plan before it (whole plans, so an
// undo gives back exactly the plan that was; a plan is a few kilobytes). An edit of a plan
// the dock no longer shows (another was opened since) does nothing and leaves the stack.
class PlanEditCommand : public QUndoCommand {
 public:
  PlanEditCommand(PlanDock* dock, const QString& text, bim::FloorPlan before, bim::FloorPlan after)
      : QUndoCommand(text),
        dock_(dock),
        generation_(dock->generation()),
        before_(std::move(before)),
        after_(std::move(after)) {}
  void redo() override { show(after_); }
  void undo() override { show(before_); }

 private:
  void show(const bim::FloorPlan& plan) {
    if (dock_ && dock_->generation() == generation_) {
      dock_->showPlan(plan);
    } else {
      setObsolete(true);
    }
  }

  QPointer<PlanDock> dock_;
  int generation_;
  bim::FloorPlan before_, after_;
};

QDoubleSpinBox* metresBox(QWidget* parent, double lo, double hi, double value, const char* name) {
  auto* box = new QDoubleSpinBox(parent);
  box->setObjectName(QString::fromLatin1(name));
  box->setRange(lo, hi);
  box->setDecimals(3);
  box->setSingleStep(0.01);
  box->setSuffix(QStringLiteral(" m"));
  box->setValue(value);
  return box;
}

QPushButton* button(QWidget* parent, const QString& text, const char* name) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(QString::fromLatin1(name));
  return b;
}

}  // namespace

PlanDock::PlanDock(QUndoStack* undo, QWidget* parent)
    : QDockWidget(tr("Plan"), parent), undo_(undo), view_(new PlanView(this)) {
  setObjectName(QStringLiteral("planDock"));
  auto* body = new QWidget(this);
  auto* row = new QHBoxLayout(body);
  row->addWidget(view_, 1);
  row->addWidget(buildPanel());
  setWidget(body);
  connect(view_, &PlanView::selectionChanged, this, &PlanDock::updatePanel);
  connect(view_, &PlanView::roomDoubleClicked, this, &PlanDock::askRename);
  connect(view_, &PlanView::wallDragged, this,
          [this](int, double dx, double dy) { (void)moveWall(dx, dy); });
  updatePanel();
}

QWidget* PlanDock::buildPanel() {
  auto* panel = new QWidget(this);
  auto* col = new QVBoxLayout(panel);
  auto* open = button(panel, tr("Open Plan…"), "openPlan");
  save_ = button(panel, tr("Save Plan…"), "savePlan");
  selected_ = new QLabel(panel);
  selected_->setObjectName(QStringLiteral("planSelection"));
  selected_->setMinimumHeight(3 * selected_->fontMetrics().lineSpacing() + 4);
  auto* form = new QFormLayout;
  thickness_ = metresBox(panel, 0.01, 2.0, 0.2, "thicknessBox");
  setThickness_ = button(panel, tr("Set Thickness"), "setThickness");
  dx_ = metresBox(panel, -100, 100, 0, "moveDx");
  dy_ = metresBox(panel, -100, 100, 0, "moveDy");
  moveWall_ = button(panel, tr("Move Wall"), "moveWall");
  split_ = button(panel, tr("Split at the Click"), "splitWall");
  addDoor_ = button(panel, tr("Add Door at the Click"), "addDoor");
  addWindow_ = button(panel, tr("Add Window at the Click"), "addWindow");
  offset_ = metresBox(panel, 0, 1000, 0, "offsetBox");
  moveOpening_ = button(panel, tr("Move Opening"), "moveOpening");
  deleteOpening_ = button(panel, tr("Delete Opening"), "deleteOpening");
  status_ = new QLabel(panel);
  status_->setObjectName(QStringLiteral("planStatus"));
  status_->setWordWrap(true);
  status_->setMinimumHeight(3 * status_->fontMetrics().lineSpacing() + 4);
  status_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  form->addRow(tr("Thickness:"), thickness_);
  form->addRow(setThickness_);
  form->addRow(tr("Move by x:"), dx_);
  form->addRow(tr("Move by y:"), dy_);
  form->addRow(moveWall_);
  form->addRow(split_);
  form->addRow(addDoor_);
  form->addRow(addWindow_);
  form->addRow(tr("Offset:"), offset_);
  form->addRow(moveOpening_);
  form->addRow(deleteOpening_);
  for (QWidget* w : {static_cast<QWidget*>(open), static_cast<QWidget*>(save_),
                     static_cast<QWidget*>(selected_)}) {
    col->addWidget(w);
  }
  col->addLayout(form);
  col->addWidget(status_);
  col->addStretch(1);
  panel->setFixedWidth(240);
  // A refused edit's sentence is in the status line already: the buttons drop the status.
  connect(open, &QPushButton::clicked, this, &PlanDock::askOpen);
  connect(save_, &QPushButton::clicked, this, &PlanDock::askSave);
  connect(setThickness_, &QPushButton::clicked, this,
          [this] { (void)setThickness(thickness_->value()); });
  connect(moveWall_, &QPushButton::clicked, this,
          [this] { (void)moveWall(dx_->value(), dy_->value()); });
  connect(split_, &QPushButton::clicked, this, [this] { (void)splitAtClick(); });
  connect(addDoor_, &QPushButton::clicked, this,
          [this] { (void)addOpening(bim::Opening::Kind::Door); });
  connect(addWindow_, &QPushButton::clicked, this,
          [this] { (void)addOpening(bim::Opening::Kind::Window); });
  connect(moveOpening_, &QPushButton::clicked, this,
          [this] { (void)moveOpening(offset_->value()); });
  connect(deleteOpening_, &QPushButton::clicked, this, [this] { (void)deleteOpening(); });
  return panel;
}

const bim::FloorPlan& PlanDock::plan() const {
  return view_->plan();
}

bool PlanDock::modified() const {
  return hasPlan_ && bim::planToJson(plan()) != savedText_;
}

Status PlanDock::openPlan(const QString& path) {
  auto plan = bim::readPlanFile(path.toStdString());
  if (!plan) {
    status_->setText(QString::fromStdString(plan.error().message));
    return plan.error();
  }
  hasPlan_ = true;
  ++generation_;
  path_ = path;
  savedText_ = bim::planToJson(*plan);
  view_->select({});
  view_->setPlan(*plan, true);
  status_->setText(tr("Opened %1").arg(QFileInfo(path).fileName()));
  updatePanel();
  emit planChanged();
  return Status::success();
}

Status PlanDock::savePlan(const QString& path) {
  if (!hasPlan_) return Error::invalid("there is no plan to save");
  const std::string text = bim::planToJson(plan());
  const Status s = writeFileAtomically(path.toStdString(), text);
  if (!s) {
    status_->setText(QString::fromStdString(s.error().message));
    return s;
  }
  path_ = path;
  savedText_ = text;
  status_->setText(tr("Saved %1").arg(QFileInfo(path).fileName()));
  emit saved(path);
  return s;
}

void PlanDock::showPlan(const bim::FloorPlan& plan) {
  view_->setPlan(plan, false);
  updatePanel();
  emit planChanged();
}

Status PlanDock::edit(const QString& what, const std::function<Status(bim::FloorPlan&)>& change) {
  if (!hasPlan_) return Error::invalid("open a plan first");
  bim::FloorPlan after = plan();
  const Status s = change(after);
  if (!s) {
    status_->setText(QString::fromStdString(s.error().message));
    return s;
  }
  status_->setText(what);
  undo_->push(new PlanEditCommand(this, what, plan(), std::move(after)));
  return s;
}

Status PlanDock::setThickness(double thickness) {
  const auto& s = view_->selection();
  if (s.kind != PlanView::Pick::Wall) return Error::invalid("select a wall first");
  return edit(tr("Wall %1 %2 m thick").arg(s.wall + 1).arg(thickness, 0, 'f', 3),
              [&](bim::FloorPlan& p) { return bim::setWallThickness(p, s.wall, thickness); });
}

Status PlanDock::moveWall(double dx, double dy) {
  const auto& s = view_->selection();
  if (s.kind != PlanView::Pick::Wall) return Error::invalid("select a wall first");
  return edit(tr("Wall %1 moved by %2, %3 m").arg(s.wall + 1).arg(dx).arg(dy),
              [&](bim::FloorPlan& p) {
                return bim::moveWall(p, s.wall, {dx, dy});
              });
}

Status PlanDock::splitAtClick() {
  const auto& s = view_->selection();
  if (s.kind != PlanView::Pick::Wall) return Error::invalid("select a wall first");
  return edit(tr("Wall %1 split at %2 m").arg(s.wall + 1).arg(s.along, 0, 'f', 3),
              [&](bim::FloorPlan& p) { return bim::splitWall(p, s.wall, s.along); });
}

Status PlanDock::addOpening(bim::Opening::Kind kind) {
  const auto& s = view_->selection();
  if (s.kind != PlanView::Pick::Wall) return Error::invalid("select a wall first");
  bim::Opening o;
  o.kind = kind;
  o.width = kind == bim::Opening::Kind::Door ? 0.9 : 1.2;
  o.height = kind == bim::Opening::Kind::Door ? 2.1 : 1.2;
  o.sill = kind == bim::Opening::Kind::Door ? 0.0 : 0.9;
  o.offset = s.along - o.width / 2;
  return edit(tr("A %1 in wall %2").arg(bim::openingKindName(kind)).arg(s.wall + 1),
              [&](bim::FloorPlan& p) { return bim::addOpening(p, s.wall, o); });
}

Status PlanDock::moveOpening(double offset) {
  PlanView::Selection s = view_->selection();
  if (s.kind != PlanView::Pick::Opening) return Error::invalid("select an opening first");
  std::size_t index = s.opening;
  const Status st = edit(
      tr("Opening moved to %1 m along wall %2").arg(offset, 0, 'f', 3).arg(s.wall + 1),
      [&](bim::FloorPlan& p) { return bim::moveOpening(p, s.wall, s.opening, offset, &index); });
  if (st) {
    s.opening = index;  // re-sorted by offset: keep the moved one selected
    view_->select(s);
  }
  return st;
}

Status PlanDock::deleteOpening() {
  const auto& s = view_->selection();
  if (s.kind != PlanView::Pick::Opening) return Error::invalid("select an opening first");
  const std::size_t wall = s.wall, opening = s.opening;
  const Status st = edit(tr("Opening deleted from wall %1").arg(wall + 1),
                         [&](bim::FloorPlan& p) { return bim::deleteOpening(p, wall, opening); });
  if (st) view_->select({});
  return st;
}

Status PlanDock::renameRoom(int room, const QString& name) {
  if (room < 0) return Error::invalid("the plan has no such room");
  return edit(tr("Room renamed %1").arg(name), [&](bim::FloorPlan& p) {
    return bim::renameRoom(p, static_cast<std::size_t>(room), name.trimmed().toStdString());
  });
}

void PlanDock::updatePanel() {
  const auto& s = view_->selection();
  const bool wall = s.kind == PlanView::Pick::Wall, opening = s.kind == PlanView::Pick::Opening;
  for (QWidget* w : {static_cast<QWidget*>(thickness_), static_cast<QWidget*>(setThickness_),
                     static_cast<QWidget*>(dx_), static_cast<QWidget*>(dy_),
                     static_cast<QWidget*>(moveWall_), static_cast<QWidget*>(split_),
                     static_cast<QWidget*>(addDoor_), static_cast<QWidget*>(addWindow_)}) {
    w->setEnabled(wall);
  }
  offset_->setEnabled(opening);
  moveOpening_->setEnabled(opening);
  deleteOpening_->setEnabled(opening);
  save_->setEnabled(hasPlan_);
  const auto& p = plan();
  if (wall) {
    const auto& w = p.walls[s.wall];
    thickness_->setValue(w.thickness);
    selected_->setText(tr("Wall %1: %2 m long\n%3 m thick%4\n%5 opening(s), clicked at %6 m")
                           .arg(s.wall + 1)
                           .arg(w.length(), 0, 'f', 3)
                           .arg(w.thickness, 0, 'f', 3)
                           .arg(w.thicknessAssumed ? tr(" (assumed)") : QString())
                           .arg(w.openings.size())
                           .arg(s.along, 0, 'f', 2));
  } else if (opening) {
    const auto& o = p.walls[s.wall].openings[s.opening];
    offset_->setValue(o.offset);
    selected_->setText(tr("A %1 in wall %2\n%3 x %4 m, sill %5 m\nat %6 m along the wall")
                           .arg(bim::openingKindName(o.kind))
                           .arg(s.wall + 1)
                           .arg(o.width, 0, 'f', 3)
                           .arg(o.height, 0, 'f', 3)
                           .arg(o.sill, 0, 'f', 2)
                           .arg(o.offset, 0, 'f', 3));
  } else if (s.kind == PlanView::Pick::Room) {
    selected_->setText(tr("%1\n(double-click to rename)").arg(PlanView::roomText(p.rooms[s.room])));
  } else {
    selected_->setText(
        hasPlan_
            ? tr("%1 walls, %2 rooms\nclick one to edit it").arg(p.walls.size()).arg(p.rooms.size())
            : tr("No plan: Open Plan… or\nFile > Export Model… first"));
  }
}

void PlanDock::askOpen() {
  const QString f = QFileDialog::getOpenFileName(
      this, tr("Open Floor Plan"), QFileInfo(path_).path(), tr("Floor plans (*.json)"));
  if (!f.isEmpty()) (void)openPlan(f);
}

void PlanDock::askSave() {
  const QString f = QFileDialog::getSaveFileName(this, tr("Save Floor Plan"), path_,
                                                 tr("Floor plans (*.plan.json *.json)"));
  if (!f.isEmpty()) (void)savePlan(f);
}

void PlanDock::askRename(int room) {
  if (room < 0 || static_cast<std::size_t>(room) >= plan().rooms.size()) return;
  bool ok = false;
  const QString name = QInputDialog::getText(
      this, tr("Rename Room"), tr("Name:"), QLineEdit::Normal,
      QString::fromStdString(plan().rooms[static_cast<std::size_t>(room)].name), &ok);
  if (ok) (void)renameRoom(room, name);
}

}  // namespace traverse::gui
