#pragma once
// Internal to CloudView (CloudView.cpp, CloudViewPick.cpp): the layers and VTK objects.
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "CloudView.hpp"
#include "core/PointCloud.hpp"
#include "window/octree/OctreeLayer.hpp"

class QTimer;

namespace traverse::gui {

struct CloudView::Impl {
  struct Layer {
    std::shared_ptr<const PointCloud> cloud;   // VTK reads its positions in place
    std::shared_ptr<const PointCloud> sample;  // the level-of-detail subset, if any
    vtkSmartPointer<vtkPolyData> poly;
    vtkSmartPointer<vtkPolyData> samplePoly;
    vtkSmartPointer<vtkPolyDataMapper> mapper;
    vtkSmartPointer<vtkActor> actor;
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // cloud origin - scene origin
    bool visible = true;
    bool showingSample = false;
    std::unique_ptr<OctreeLayer> octree;  // an indexed cloud: `cloud` and `poly` stay empty
  };

  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkLookupTable> lut;         // continuous: height, intensity, ring
  vtkNew<vtkLookupTable> categories;  // pose, plane, label
  vtkNew<vtkLookupTable> distanceLut;  // distance: fixed range, NaN grey
  vtkNew<vtkScalarBarActor> colourBar;  // the distance scale, in Distance mode
  vtkNew<vtkPlane> clipPlane;
  std::vector<Layer> layers;
  Eigen::Vector3d sceneOrigin = Eigen::Vector3d::Zero();
  ColourMode mode = ColourMode::Height;
  float pointSize = 0.0f;  // 0: automatic
  bool edl = false;
  std::optional<double> clipAbove;
  std::size_t lodThreshold = 2000000;
  bool interacting = false;
  PointBudget budget;
  QTimer* renderSoon = nullptr;  // coalesces the frames asked for by arriving tiles

  bool validId(int id) const { return id >= 0 && static_cast<std::size_t>(id) < layers.size(); }
  // The shown props' bounds widened by every visible indexed cloud's box (its tiles count
  // before they arrive); false when no indexed cloud is visible (CloudViewOctree.cpp).
  bool sceneBounds(double bounds[6]) const;
};

}  // namespace traverse::gui
