#pragma once
// A building model drawn over the cloud: the plan's solids (bim::planMeshes: walls with their
// openings cut, columns, the floor slabs; the ceilings left out so the rooms stay visible from
// above) as one translucent surface, walls blue-grey, columns orange, floors sand. In the
// CloudView's main renderer, in the plan's world frame. Threading: UI thread only; holds the
// view weakly (ViewOverlay).
#include <memory>
#include <vector>

#include "mesh/TriangleMesh.hpp"
#include "window/ViewOverlay.hpp"

namespace traverse::gui {

class CloudView;

class ModelOverlay {
 public:
  explicit ModelOverlay(CloudView* view);
  ~ModelOverlay();
  ModelOverlay(const ModelOverlay&) = delete;
  ModelOverlay& operator=(const ModelOverlay&) = delete;

  void show(const std::vector<mesh::TriangleMesh>& meshes);  // replaces the last; renders
  void clear();                                              // renders
  std::size_t triangleCount() const { return triangles_; }   // drawn (0 when cleared)

 private:
  struct Vtk;
  ViewOverlay overlay_;
  std::unique_ptr<Vtk> vtk_;
  std::size_t triangles_ = 0;
};

}  // namespace traverse::gui
