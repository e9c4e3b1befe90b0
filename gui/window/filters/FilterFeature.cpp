#include "FilterFeature.hpp"

#include <QAction>
#include <QLocale>
#include <QMenu>
#include <QStatusBar>
#include <QUndoCommand>
#include <QUndoStack>
#include <memory>

#include "FilterDialog.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui {
namespace {

// One filter run on one layer: redo shows the filtered cloud, undo the one before.
class FilterLayerCommand : public QUndoCommand {
 public:
  FilterLayerCommand(MainWindow* window, int layer, std::shared_ptr<const PointCloud> before,
                     std::shared_ptr<const PointCloud> after)
      : QUndoCommand(QObject::tr("Filter layer %1").arg(layer + 1)),
        window_(window),
        layer_(layer),
        before_(std::move(before)),
        after_(std::move(after)) {}
  void redo() override { show(*after_); }
  void undo() override { show(*before_); }

 private:
  void show(const PointCloud& cloud) {
    window_->view()->replaceCloud(layer_, cloud);
    window_->updateStatus();
  }

  MainWindow* window_;
  int layer_;
  std::shared_ptr<const PointCloud> before_, after_;
};

}  // namespace

FilterFeature::FilterFeature(MainWindow* window, QMenu* tools, QUndoStack* undo)
    : QObject(window),
      window_(window),
      undo_(undo),
      action_(tools->addAction(tr("&Filter…"))),
      dialog_(new FilterDialog(window->view(), window)) {
  setObjectName(QStringLiteral("FilterFeature"));
  action_->setObjectName(QStringLiteral("filterAction"));
  action_->setStatusTip(tr("Outlier removal, smoothing and thinning of a layer, with a preview"));
  connect(action_, &QAction::triggered, this, &FilterFeature::showDialog);
  connect(dialog_, &FilterDialog::applied, this,
          [this](int layer, std::shared_ptr<const PointCloud> before,
                 std::shared_ptr<const PointCloud> after, const QString&) {
            const auto kept = after->size(), was = before->size();
            undo_->push(new FilterLayerCommand(window_, layer, std::move(before),
                                               std::move(after)));
            window_->statusBar()->showMessage(
                tr("Filtered layer %1: %2 of %3 points kept (Edit > Undo restores it)")
                    .arg(layer + 1)
                    .arg(QLocale().toString(static_cast<qulonglong>(kept)),
                         QLocale().toString(static_cast<qulonglong>(was))));
          });
}

void FilterFeature::showDialog() {
  dialog_->refreshLayers();
  dialog_->show();
  dialog_->raise();
}

}  // namespace traverse::gui
