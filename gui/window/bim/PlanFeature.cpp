#include "PlanFeature.hpp"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QLineEdit>
#include <QMenu>
#include <QRadioButton>
#include <QStatusBar>

#include "ExportModelDialog.hpp"
#include "ExportModelFeature.hpp"
#include "PlanDock.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui {

PlanFeature::PlanFeature(MainWindow* window, QMenu* tools, QUndoStack* undo)
    : QObject(window),
      window_(window),
      action_(new QAction(tr("Floor &Plan…"), this)),
      dock_(new PlanDock(undo, window)) {
  setObjectName(QStringLiteral("PlanFeature"));
  action_->setObjectName(QStringLiteral("planViewAction"));
  action_->setStatusTip(tr("The floor plan in 2-D: walls, openings and rooms, edited with undo"));
  tools->addAction(action_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock_);
  dock_->hide();
  connect(action_, &QAction::triggered, this, &PlanFeature::showPlan);
  connect(window->exportModel()->dialog(), &ExportModelDialog::exported, this,
          [this](const QStringList& files) { onExported(files); });
  connect(dock_, &PlanDock::saved, this, &PlanFeature::onSaved);
}

void PlanFeature::showPlan() {
  if (!dock_->hasPlan() || (!dock_->modified() && !kept_.isEmpty() && kept_ != dock_->planPath())) {
    QString path = kept_;
    if (path.isEmpty()) {
      path = QFileDialog::getOpenFileName(window_, tr("Open Floor Plan"), QString(),
                                          tr("Floor plans (*.json)"));
    }
    if (!path.isEmpty()) (void)dock_->openPlan(path);
  }
  dock_->show();
  dock_->raise();
}

void PlanFeature::onExported(const QStringList& files) {
  // A layer's export keeps its plan as NAME.plan.json; a plan file's export used that file.
  for (const QString& f : files) {
    if (f.endsWith(QStringLiteral(".plan.json"))) kept_ = f;
  }
  const ExportModelDialog* dialog = window_->exportModel()->dialog();
  if (dialog->fromPlanButton()->isChecked()) kept_ = dialog->planEdit()->text().trimmed();
  if (dock_->isVisible() && !dock_->modified() && !kept_.isEmpty()) (void)dock_->openPlan(kept_);
}

void PlanFeature::onSaved(const QString& path) {
  ExportModelDialog* dialog = window_->exportModel()->dialog();
  dialog->planEdit()->setText(path);
  dialog->fromPlanButton()->setChecked(true);
  kept_ = path;
  window_->statusBar()->showMessage(
      tr("Saved the plan as %1; File > Export Model… exports it").arg(QFileInfo(path).fileName()));
}

}  // namespace traverse::gui
