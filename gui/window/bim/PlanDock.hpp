#pragma once
// The Plan dock: a floor plan (plan.json) in a PlanView with its edits beside it. Select a
// wall to set its thickness, move it (drag it across, or by a numeric offset) or split it
// where it was clicked;
// select an opening to move it along its wall or delete it; add a door or a window on a wall
// where it was clicked; double-click a room to rename it. Every edit is a bim/PlanEdit
// operation pushed on the window's undo stack (Edit > Undo / Redo, Ctrl+Z) as the plan
// before and after it, so undo gives back the plan exactly; a refused edit changes nothing
// and its sentence shows under the buttons. Open Plan… reads a plan.json, Save Plan… writes
// it atomically (engine PlanJson). Threading: UI thread only.
#include <QDockWidget>
#include <QString>
#include <functional>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QUndoStack;

namespace traverse::gui {

class PlanView;

class PlanDock : public QDockWidget {
  Q_OBJECT

 public:
  PlanDock(QUndoStack* undo, QWidget* parent);

  PlanView* view() const { return view_; }
  const bim::FloorPlan& plan() const;
  bool hasPlan() const { return hasPlan_; }
  QString planPath() const { return path_; }  // the file last opened or saved
  bool modified() const;                      // the plan differs from that file's text

  // Replaces the plan (not an undoable edit; the edits of the plan before it are dropped from
  // the undo stack when undo or redo reaches them).
  Status openPlan(const QString& path);
  Status savePlan(const QString& path);

  // The edits on the view's selection (what the buttons do); a refused edit's error.
  Status setThickness(double thickness);
  Status moveWall(double dx, double dy);
  Status splitAtClick();
  Status moveOpening(double offset);
  Status deleteOpening();
  Status addOpening(bim::Opening::Kind kind);  // a door 0.9 x 2.1 m or a window 1.2 x 1.2 m
                                               // on a 0.9 m sill, centred on the click
  Status renameRoom(int room, const QString& name);

  // Test hooks: the widgets a person uses.
  QDoubleSpinBox* thicknessBox() const { return thickness_; }
  QPushButton* thicknessButton() const { return setThickness_; }
  QDoubleSpinBox* offsetBox() const { return offset_; }
  QPushButton* moveOpeningButton() const { return moveOpening_; }
  QLabel* statusLabel() const { return status_; }

  // Shows `plan` as the current one (the undo commands' way back and forth).
  void showPlan(const bim::FloorPlan& plan);
  int generation() const { return generation_; }  // counts the plans opened

 signals:
  void saved(const QString& path);
  void planChanged();

 private:
  Status edit(const QString& what, const std::function<Status(bim::FloorPlan&)>& change);
  QWidget* buildPanel();
  void updatePanel();
  void askOpen();
  void askSave();
  void askRename(int room);

  QUndoStack* undo_;
  PlanView* view_;
  bool hasPlan_ = false;
  int generation_ = 0;
  QString path_;
  std::string savedText_;
  QLabel* selected_ = nullptr;
  QLabel* status_ = nullptr;
  QDoubleSpinBox* thickness_ = nullptr;
  QDoubleSpinBox* dx_ = nullptr;
  QDoubleSpinBox* dy_ = nullptr;
  QDoubleSpinBox* offset_ = nullptr;
  QPushButton* setThickness_ = nullptr;
  QPushButton* moveWall_ = nullptr;
  QPushButton* split_ = nullptr;
  QPushButton* moveOpening_ = nullptr;
  QPushButton* deleteOpening_ = nullptr;
  QPushButton* addDoor_ = nullptr;
  QPushButton* addWindow_ = nullptr;
  QPushButton* save_ = nullptr;
};

}  // namespace traverse::gui
