#pragma once
// Tools > Filter… (FilterDialog) wired into the window: the filtered cloud replaces its
// layer's points as one step on the window's undo stack (Edit > Undo gives the layer its
// original back, Redo the filtered one again), and the status bar says what was kept.
// The undo step holds both clouds (shared, not copied again).
// Threading: UI thread only.
#include <QObject>

class QAction;
class QMenu;
class QUndoStack;

namespace traverse::gui {

class FilterDialog;
class MainWindow;

class FilterFeature : public QObject {
  Q_OBJECT

 public:
  FilterFeature(MainWindow* window, QMenu* tools, QUndoStack* undo);

  QAction* filterAction() const { return action_; }
  FilterDialog* dialog() const { return dialog_; }
  void showDialog();

 private:
  MainWindow* window_;
  QUndoStack* undo_;
  QAction* action_;
  FilterDialog* dialog_;
};

}  // namespace traverse::gui
