#include "SlamWorkspace.hpp"

#include <QAction>
#include <QCheckBox>
#include <QFileDialog>
#include <QLocale>
#include <QMainWindow>
#include <QTimer>

#include "ImagePairDock.hpp"
#include "PoseHighlight.hpp"
#include "PoseTreeDock.hpp"
#include "SlamDialog.hpp"
#include "SlamResultLoader.hpp"
#include "TrajectoryActor.hpp"
#include "window/CloudView.hpp"

namespace traverse::gui {

SlamWorkspace::SlamWorkspace(QMainWindow* window, CloudView* view)
    : QObject(window),
      window_(window),
      view_(view),
      poseTree_(new PoseTreeDock(window)),
      imagePair_(new ImagePairDock(window)),
      loader_(new SlamResultLoader(window)),
      processAction_(new QAction(tr("&SLAM Post-process…"), this)),
      openAction_(new QAction(tr("Open SLAM &Result…"), this)),
      highlight_(std::make_unique<PoseHighlight>(view)),
      trajectory_(std::make_unique<TrajectoryActor>(view)) {
  window->addDockWidget(Qt::LeftDockWidgetArea, poseTree_);
  window->addDockWidget(Qt::RightDockWidgetArea, imagePair_);
  poseTree_->hide();
  imagePair_->hide();
  connect(processAction_, &QAction::triggered, this, &SlamWorkspace::showDialog);
  connect(openAction_, &QAction::triggered, this, &SlamWorkspace::chooseResultFolder);
  connect(loader_, &SlamResultLoader::loaded, this, &SlamWorkspace::show);
  connect(poseTree_, &PoseTreeDock::selectionChanged, this, &SlamWorkspace::onSelection);
  connect(poseTree_, &PoseTreeDock::selectedOnlyToggled, this, &SlamWorkspace::updateScene);
}

SlamWorkspace::~SlamWorkspace() = default;

SlamDialog* SlamWorkspace::dialog() {
  if (dialog_ == nullptr) {
    dialog_ = new SlamDialog(window_);
    connect(dialog_, &SlamDialog::resultReady, this, &SlamWorkspace::openResult);
  }
  return dialog_;
}

void SlamWorkspace::showDialog() {
  dialog()->show();
  dialog_->raise();
  dialog_->activateWindow();
}

void SlamWorkspace::chooseResultFolder() {
  const QString folder = QFileDialog::getExistingDirectory(window_, tr("Open SLAM Result"));
  if (!folder.isEmpty()) openResult(folder);
}

bool SlamWorkspace::openResult(const QString& path) { return loader_->open(path); }

void SlamWorkspace::show(std::shared_ptr<const SlamResultData> result) {
  if (view_ == nullptr) return;
  if (layer_ >= 0) view_->setLayerVisible(layer_, false);  // the previous result
  result_ = std::move(result);
  selection_.clear();
  alone_ = false;
  highlight_->clear();
  layer_ = view_->addCloud(result_->cloud);
  trajectory_->show(*result_);
  poseTree_->showResult(*result_);
  poseTree_->show();
  imagePair_->show();
  // The tree and the pictures are what this result is read with: give them room.
  window_->resizeDocks({poseTree_, imagePair_}, {380, 420}, Qt::Horizontal);
  QTimer::singleShot(0, this, [this] {  // once the shown docks are laid out
    window_->resizeDocks({poseTree_, imagePair_}, {520, 560}, Qt::Vertical);
  });
  imagePair_->showPose(nullptr, result_->recordingStart);
  view_->render();
  emit resultShown(result_->folder);
  emit sceneChanged();
}

void SlamWorkspace::clear() {
  result_.reset();
  selection_.clear();
  layer_ = -1;
  alone_ = false;
  highlight_->clear();
  trajectory_->clear();
  poseTree_->clear();
  poseTree_->hide();
  imagePair_->hide();
  imagePair_->showPose(nullptr, 0.0);
  emit sceneChanged();
}

std::size_t SlamWorkspace::alonePointCount() const {
  return alone_ ? highlight_->pointCount() : 0;
}

void SlamWorkspace::onSelection(const std::vector<int>& nodes, int current) {
  if (result_ == nullptr) return;
  selection_ = nodes;
  const int shown = current >= 0 ? current : (nodes.empty() ? -1 : nodes.back());
  imagePair_->showPose(shown >= 0 ? &result_->nodes[static_cast<std::size_t>(shown)] : nullptr,
                       result_->recordingStart);
  updateScene();
}

void SlamWorkspace::updateScene() {
  if (result_ == nullptr || view_ == nullptr) return;
  const bool alone = poseTree_->selectedOnlyBox()->isChecked() && !selection_.empty();
  alone_ = alone;
  highlight_->show(*result_, selection_, alone);
  trajectory_->setSelected(selection_);
  view_->setLayerVisible(layer_, !alone);  // renders
  emit sceneChanged();
}

QString SlamWorkspace::selectionText() const {
  if (selection_.empty()) return {};
  const QString poses = selection_.size() == 1 ? tr("1 pose")
                                               : tr("%1 poses").arg(selection_.size());
  return tr("%1, %2 points selected")
      .arg(poses, QLocale().toString(static_cast<qulonglong>(highlight_->pointCount())));
}

}  // namespace traverse::gui
