#pragma once
// The SLAM trajectory in the CloudView: every pose of trajectory.tum joined by a polyline, and
// a marker (a round point) at each pose-tree keyframe; the selected keyframes' markers are
// drawn in the highlight colour. Positions are map-frame metres; the overlay is placed
// relative to the view's scene origin, in an overlay layer drawn over the cloud.
// Threading: UI thread only.
#include <QPointer>
#include <cstddef>
#include <memory>
#include <vector>

#include "SlamResult.hpp"

namespace traverse::gui {

class CloudView;

class TrajectoryActor {
 public:
  explicit TrajectoryActor(CloudView* view);
  // Takes the overlay out of the view's render window if that still exists (held weakly: the
  // view may go first). show() does nothing once the view is gone.
  ~TrajectoryActor();
  TrajectoryActor(const TrajectoryActor&) = delete;
  TrajectoryActor& operator=(const TrajectoryActor&) = delete;

  // The line follows `result.trajectory` (or the keyframes when it is empty). Does not render.
  void show(const SlamResultData& result);
  void setSelected(const std::vector<int>& nodes);  // indexes of result.nodes
  void clear();

  std::size_t linePointCount() const;
  std::size_t markerCount() const;
  std::size_t selectedMarkerCount() const { return selected_; }

 private:
  void ensureInView();  // the overlay shows

  struct Vtk;
  QPointer<CloudView> view_;
  std::unique_ptr<Vtk> vtk_;
  std::size_t selected_ = 0;
};

}  // namespace traverse::gui
