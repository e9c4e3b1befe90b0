#pragma once
// Tools > Compare… wired into the window: the Compare dock (right, a tab beside the others)
// computes cloud-to-cloud distances of layer B to layer A (engine/compare: optionally
// registerClouds first, then cloudToCloud and distanceStatistics) on copies of both, off the
// UI thread (BackgroundJob: progress, Cancel). Then layer B is coloured by its distances
// (View > Colour by Distance; the colour bar spans the distances' range, min to max) and the
// dock shows the registration, the histogram and the statistics. Save writes stats.json
// (compare::compareJson), atomically.
// Like the plane colouring this is a view mode: B's cloud is untouched — when registered, the
// distances are those of the registered copy, drawn on B where it lies.
// Threading: UI thread only; the job reads its own copies of the layers' clouds.
#include <QObject>
#include <QString>
#include <memory>
#include <optional>

#include "compare/CompareJson.hpp"
#include "core/PointCloud.hpp"
#include "core/Result.hpp"

class QAction;
class QMenu;

namespace traverse::gui {

class BackgroundJob;
class CompareDock;
class MainWindow;

// What one comparison gave (the job's output).
struct CompareOutcome {
  compare::CompareReport report;
  std::vector<float> distance;  // [m] per point of B, NaN beyond reach
};

class CompareFeature : public QObject {
  Q_OBJECT

 public:
  CompareFeature(MainWindow* window, QMenu* tools);
  ~CompareFeature() override;  // cancels and waits for a running job

  QAction* compareAction() const { return action_; }
  QAction* colourAction() const { return colour_; }  // View > Colour by Distance
  CompareDock* dock() const { return dock_; }
  BackgroundJob* job() const { return job_; }
  void showDock();
  Status start();  // what Compare does; an error when it cannot start (also shown)
  Status saveJson(const QString& path) const;
  const CompareOutcome* outcome() const { return outcome_.get(); }  // null before the first
  int outcomeLayer() const { return outcomeLayer_; }                // B's layer

 signals:
  void finished(const QString& message);  // the status line: the result, an error, cancelled

 private:
  void done(const Status& status);
  void say(const QString& message);
  void saveDialog();

  MainWindow* window_;
  QAction* action_;
  QAction* colour_;
  BackgroundJob* job_;
  CompareDock* dock_;
  std::shared_ptr<CompareOutcome> running_;
  int jobLayer_ = -1;
  std::size_t jobPoints_ = 0;
  std::shared_ptr<const CompareOutcome> outcome_;
  int outcomeLayer_ = -1;
};

}  // namespace traverse::gui
