#pragma once
// The selected scenes of a SLAM result drawn over the full cloud: the points of the selected
// pose-tree nodes (their cloud.ply ranges) as one overlay actor in the CloudView. Highlighted,
// they are drawn larger in one bright colour on top of the full cloud; alone (the full cloud
// hidden by the caller), they are coloured by height. Threading: UI thread only.
#include <cstddef>
#include <memory>
#include <vector>

#include "SlamResult.hpp"
#include "window/ViewOverlay.hpp"

namespace traverse::gui {

class CloudView;

class PoseHighlight {
 public:
  explicit PoseHighlight(CloudView* view);
  // The overlay taken out of the view's renderer if that still exists (ViewOverlay). show()
  // does nothing once the view is gone.
  ~PoseHighlight();
  PoseHighlight(const PoseHighlight&) = delete;
  PoseHighlight& operator=(const PoseHighlight&) = delete;

  // `nodes` index result.nodes; an empty list hides the overlay. Does not render.
  void show(const SlamResultData& result, const std::vector<int>& nodes, bool alone);
  void clear();
  std::size_t pointCount() const { return points_; }  // points of the overlay

 private:
  struct Vtk;
  ViewOverlay overlay_;
  std::unique_ptr<Vtk> vtk_;
  std::size_t points_ = 0;
};

}  // namespace traverse::gui
