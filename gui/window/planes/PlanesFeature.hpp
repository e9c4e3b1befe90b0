#pragma once
// Tools > Planes… wired into the window: the Planes dock (right) runs engine/segment's
// extractPlanes on a copy of the chosen layer off the UI thread (BackgroundJob: progress,
// Cancel), then colours that layer by plane (View > Colour by Plane: each plane its colour,
// points on no plane grey) and lists the planes. Selecting rows highlights those planes
// (PlaneHighlight) and says one plane's numbers, or for two planes their distance when
// parallel within kParallelDeg (segment::planePairDistance) or the angle between them.
// Export writes planes.json (segment::planesJson), atomically.
// The colouring is a view mode, not an edit: the layer's cloud is untouched and choosing the
// previous colour mode again shows it as before; nothing goes on the undo stack.
// Threading: UI thread only; the job reads its own copy of the layer's cloud.
#include <QObject>
#include <QString>
#include <memory>
#include <optional>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "segment/PlanePair.hpp"
#include "segment/Planes.hpp"

class QAction;
class QMenu;

namespace traverse::gui {

class BackgroundJob;
class MainWindow;
class PlaneHighlight;
class PlanesDock;

class PlanesFeature : public QObject {
  Q_OBJECT

 public:
  static constexpr double kParallelDeg = 2.0;  // two planes this close in angle are parallel

  PlanesFeature(MainWindow* window, QMenu* tools);
  ~PlanesFeature() override;  // cancels and waits for a running job

  QAction* planesAction() const { return action_; }
  PlanesDock* dock() const { return dock_; }
  BackgroundJob* job() const { return job_; }
  void showDock();
  Status find();  // what Find Planes does; an error when it cannot start (also shown)
  Status exportJson(const QString& path) const;
  // The last result, its layer and the cloud it came from (null before the first).
  const segment::PlaneResult* result() const { return result_.get(); }
  int resultLayer() const { return resultLayer_; }
  // Two selected planes: their distance or angle; nullopt otherwise.
  std::optional<segment::PlanePairDistance> pairDistance() const { return pair_; }
  PlaneHighlight* highlight() const { return highlight_.get(); }

 signals:
  void finished(const QString& message);  // the status line: planes found, an error, cancelled

 private:
  void done(const Status& status);
  void onSelection();
  void say(const QString& message);
  void exportDialog();

  MainWindow* window_;
  QAction* action_;
  BackgroundJob* job_;
  PlanesDock* dock_;
  std::unique_ptr<PlaneHighlight> highlight_;
  std::shared_ptr<const PointCloud> input_;  // the job's (and the result's) cloud
  std::shared_ptr<segment::PlaneResult> output_;
  segment::PlaneSettings settings_;
  int jobLayer_ = -1;
  std::shared_ptr<const segment::PlaneResult> result_;
  std::shared_ptr<const PointCloud> resultCloud_;
  segment::PlaneSettings resultSettings_;
  int resultLayer_ = -1;
  std::optional<segment::PlanePairDistance> pair_;
};

}  // namespace traverse::gui
