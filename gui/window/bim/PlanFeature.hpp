#pragma once
// Tools > Floor Plan… (the Plan dock, PlanDock) wired into the window: the entry shows the
// dock with the plan File > Export Model… last kept (NAME.plan.json of a layer's export, or
// the plan file it exported), or asks for a plan.json when there is none yet; the dock's
// edits go on the window's undo stack (Edit > Undo / Redo). Save Plan… makes the saved file
// the Export Model… dialog's plan file, so the next export writes the edited plan.
// Threading: UI thread only.
#include <QObject>
#include <QString>

class QAction;
class QMenu;
class QUndoStack;

namespace traverse::gui {

class MainWindow;
class PlanDock;

class PlanFeature : public QObject {
  Q_OBJECT

 public:
  // Needs the window's ExportModelFeature (constructed before it).
  PlanFeature(MainWindow* window, QMenu* tools, QUndoStack* undo);

  QAction* planAction() const { return action_; }
  PlanDock* dock() const { return dock_; }
  QString keptPlan() const { return kept_; }  // the last export's plan file, or empty
  void showPlan();

 private:
  void onExported(const QStringList& files);
  void onSaved(const QString& path);

  MainWindow* window_;
  QAction* action_;
  PlanDock* dock_;
  QString kept_;
};

}  // namespace traverse::gui
