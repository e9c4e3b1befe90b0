#pragma once
// File > Export Model… (ExportModelDialog) wired into the window: the entry opens the dialog
// on the view's layers, the status bar says how many files an export wrote and where, and the
// exported building model is drawn over the cloud (ModelOverlay) while the dialog's "Show the
// model" box is checked.
// Threading: UI thread only.
#include <QObject>
#include <memory>

class QAction;
class QMenu;

namespace traverse::gui {

class ExportModelDialog;
class MainWindow;
class ModelOverlay;

class ExportModelFeature : public QObject {
  Q_OBJECT

 public:
  // The entry goes into `file` before its `before` action (null: at the end).
  ExportModelFeature(MainWindow* window, QMenu* file, QAction* before);
  ~ExportModelFeature() override;

  QAction* exportAction() const { return action_; }
  ExportModelDialog* dialog() const { return dialog_; }
  void showDialog();
  const ModelOverlay& model() const { return *model_; }

 private:
  MainWindow* window_;
  QAction* action_;
  ExportModelDialog* dialog_;
  std::unique_ptr<ModelOverlay> model_;
  void updateModel();
};

}  // namespace traverse::gui
