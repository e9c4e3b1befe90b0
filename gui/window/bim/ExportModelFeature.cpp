#include "ExportModelFeature.hpp"

#include <QAction>
#include <QFileInfo>
#include <QMenu>
#include <QStatusBar>

#include <QCheckBox>

#include "ExportModelDialog.hpp"
#include "ModelOverlay.hpp"
#include "bim/PlanModel.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui {

ExportModelFeature::ExportModelFeature(MainWindow* window, QMenu* file, QAction* before)
    : QObject(window),
      window_(window),
      action_(new QAction(tr("&Export Model…"), this)),
      dialog_(new ExportModelDialog(window->view(), window->slam(), window)),
      model_(std::make_unique<ModelOverlay>(window->view())) {
  setObjectName(QStringLiteral("ExportModelFeature"));
  action_->setObjectName(QStringLiteral("exportModelAction"));
  action_->setStatusTip(
      tr("A layer's floor plan or a plan file as IFC4, DXF, SVG, meshes or a 3-D print"));
  file->insertAction(before, action_);
  connect(action_, &QAction::triggered, this, &ExportModelFeature::showDialog);
  connect(dialog_, &ExportModelDialog::exported, this, [this](const QStringList& files) {
    window_->statusBar()->showMessage(
        tr("Exported %n file(s) to %1", nullptr, files.size())
            .arg(files.isEmpty() ? QString() : QFileInfo(files.front()).absolutePath()));
    updateModel();
  });
  connect(dialog_->showModelBox(), &QCheckBox::toggled, this, &ExportModelFeature::updateModel);
}

ExportModelFeature::~ExportModelFeature() = default;

void ExportModelFeature::updateModel() {
  const auto plan = dialog_->lastPlan();
  if (plan == nullptr || !dialog_->showModelBox()->isChecked()) {
    model_->clear();
    return;
  }
  auto meshes = bim::planMeshes(*plan);  // an exported plan is a valid one: this succeeds
  if (meshes) {
    model_->show(*meshes);
  } else {
    model_->clear();
  }
}

void ExportModelFeature::showDialog() {
  dialog_->refreshLayers();
  dialog_->show();
  dialog_->raise();
}

}  // namespace traverse::gui
