#pragma once
// File > Export Model… (ExportModelDialog) wired into the window: the entry opens the dialog
// on the view's layers, and the status bar says how many files an export wrote and where.
// Threading: UI thread only.
#include <QObject>

class QAction;
class QMenu;

namespace traverse::gui {

class ExportModelDialog;
class MainWindow;

class ExportModelFeature : public QObject {
  Q_OBJECT

 public:
  // The entry goes into `file` before its `before` action (null: at the end).
  ExportModelFeature(MainWindow* window, QMenu* file, QAction* before);

  QAction* exportAction() const { return action_; }
  ExportModelDialog* dialog() const { return dialog_; }
  void showDialog();

 private:
  MainWindow* window_;
  QAction* action_;
  ExportModelDialog* dialog_;
};

}  // namespace traverse::gui
