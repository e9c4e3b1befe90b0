#pragma once
// The selected planes drawn over their layer: their points larger in one bright colour and
// their outlines (the engine's hulls) as closed white lines, one overlay in the CloudView.
// Threading: UI thread only. Holds the view weakly (it may go first).
#include <QPointer>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/PointCloud.hpp"
#include "segment/Planes.hpp"

namespace traverse::gui {

class CloudView;

class PlaneHighlight {
 public:
  explicit PlaneHighlight(CloudView* view);
  ~PlaneHighlight();
  PlaneHighlight(const PlaneHighlight&) = delete;
  PlaneHighlight& operator=(const PlaneHighlight&) = delete;

  // The planes `ids` of `result`, found in `cloud` (the layer's); empty ids hide it. Renders.
  void show(const PointCloud& cloud, const segment::PlaneResult& result,
            const std::vector<int>& ids);
  void clear();
  std::size_t pointCount() const { return points_; }

  static constexpr double kColour[3] = {1.0, 0.85, 0.1};  // the points (RGB 0..1)

 private:
  struct Vtk;
  QPointer<CloudView> view_;
  std::unique_ptr<Vtk> vtk_;
  std::size_t points_ = 0;
};

}  // namespace traverse::gui
