#pragma once
// The SLAM part of the main window (seed 000 Figures 4 and 5): the SLAM Post-process dialog
// (created on first use), the Composition dock (PoseTreeDock) and the Image Pair dock, and a
// result shown in the CloudView: the cloud as a layer, the selected poses' points highlighted
// (or shown alone), the trajectory as a line with a marker per keyframe. A finished run opens
// its result; File > Open of a result folder or its posetree.json does too.
// Opening a result hides the layer of the previous one. The overlays (highlight, trajectory)
// hold the view weakly: whichever of view and workspace goes first, nothing dangles.
// Threading: UI thread only.
#include <QObject>
#include <QPointer>
#include <memory>
#include <vector>

#include "SlamResult.hpp"

class QAction;
class QMainWindow;

namespace traverse::gui {

class CloudView;
class ImagePairDock;
class PoseHighlight;
class PoseTreeDock;
class SlamDialog;
class SlamResultLoader;
class TrajectoryActor;

class SlamWorkspace : public QObject {
  Q_OBJECT

 public:
  SlamWorkspace(QMainWindow* window, CloudView* view);
  ~SlamWorkspace() override;

  QAction* processAction() const { return processAction_; }  // Tools > SLAM Post-process…
  QAction* openResultAction() const { return openAction_; }   // File > Open SLAM Result…

  bool openResult(const QString& path);  // folder or posetree.json; false while one loads
  // Forgets the shown result: docks hidden, overlays cleared. The caller removes the view's
  // layers (the result's cloud is one of them).
  void clear();
  SlamDialog* dialog();
  void showDialog();

  PoseTreeDock* poseTree() const { return poseTree_; }
  ImagePairDock* imagePair() const { return imagePair_; }
  SlamResultLoader* loader() const { return loader_; }
  const SlamResultData* result() const { return result_.get(); }
  int cloudLayer() const { return layer_; }  // -1 before a result is shown
  const PoseHighlight& highlight() const { return *highlight_; }
  const TrajectoryActor& trajectory() const { return *trajectory_; }
  QString selectionText() const;  // for the status bar, e.g. "2 poses, 51,230 points selected"
  // Points drawn besides the view's visible layers: the selection's when shown alone (the
  // result's layer is hidden then), else 0.
  std::size_t alonePointCount() const;

 signals:
  void resultShown(const QString& folder);
  void sceneChanged();  // selection or visibility changed

 private:
  void show(std::shared_ptr<const SlamResultData> result);
  void onSelection(const std::vector<int>& nodes, int current);
  void updateScene();
  void chooseResultFolder();

  QMainWindow* window_;
  QPointer<CloudView> view_;
  PoseTreeDock* poseTree_;
  ImagePairDock* imagePair_;
  SlamResultLoader* loader_;
  SlamDialog* dialog_ = nullptr;
  QAction* processAction_;
  QAction* openAction_;
  std::unique_ptr<PoseHighlight> highlight_;
  std::unique_ptr<TrajectoryActor> trajectory_;
  std::shared_ptr<const SlamResultData> result_;
  std::vector<int> selection_;
  int layer_ = -1;
  bool alone_ = false;
};

}  // namespace traverse::gui
