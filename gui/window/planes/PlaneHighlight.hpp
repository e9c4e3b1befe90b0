#pragma once
// The selected planes drawn over their layer: their points larger in one bright colour and
// their outlines (the engine's hulls) as closed white lines, one overlay in the CloudView.
// Threading: UI thread only. Holds the view weakly (ViewOverlay).
#include <cstdint>
#include <memory>
#include <vector>

#include "core/PointCloud.hpp"
#include "segment/Planes.hpp"
#include "window/ViewOverlay.hpp"

namespace traverse::gui {

class CloudView;

class PlaneHighlight {
 public:
  explicit PlaneHighlight(CloudView* view);
  ~PlaneHighlight();  // (the overlay takes its actors out)
  PlaneHighlight(const PlaneHighlight&) = delete;
  PlaneHighlight& operator=(const PlaneHighlight&) = delete;

  // The planes `ids` of `result`, found in `cloud` (the layer's); empty ids hide it. Renders.
  void show(const PointCloud& cloud, const segment::PlaneResult& result,
            const std::vector<int>& ids);
  void clear();
  std::size_t pointCount() const { return points_; }

 private:
  struct Vtk;
  ViewOverlay overlay_;
  std::unique_ptr<Vtk> vtk_;
  std::size_t points_ = 0;
};

}  // namespace traverse::gui
