#pragma once
// The selected scenes of a SLAM result drawn over the full cloud: the points of the selected
// pose-tree nodes (their cloud.ply ranges) as one overlay actor in the CloudView. Highlighted,
// they are drawn larger in one bright colour on top of the full cloud; alone (the full cloud
// hidden by the caller), they are coloured by height. Threading: UI thread only.
#include <QPointer>
#include <cstddef>
#include <memory>
#include <vector>

#include "SlamResult.hpp"

namespace traverse::gui {

class CloudView;

class PoseHighlight {
 public:
  explicit PoseHighlight(CloudView* view);
  // Takes the overlay out of the view's renderer if that still exists (held weakly: the view
  // may go first). show() does nothing once the view is gone.
  ~PoseHighlight();
  PoseHighlight(const PoseHighlight&) = delete;
  PoseHighlight& operator=(const PoseHighlight&) = delete;

  // `nodes` index result.nodes; an empty list hides the overlay. Does not render.
  void show(const SlamResultData& result, const std::vector<int>& nodes, bool alone);
  void clear();
  std::size_t pointCount() const { return points_; }  // points of the overlay

  static constexpr double kColour[3] = {1.0, 0.85, 0.1};  // highlight (RGB 0..1)

 private:
  struct Vtk;
  QPointer<CloudView> view_;
  std::unique_ptr<Vtk> vtk_;
  std::size_t points_ = 0;
};

}  // namespace traverse::gui
