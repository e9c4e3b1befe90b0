// CloudView's indexed-cloud layers: adding them, the camera's view volume for their node
// selection (before every frame), the frames their arriving tiles ask for, their style.
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <QTimer>

#include <algorithm>
#include <cmath>

#include "CloudPoly.hpp"
#include "CloudViewImpl.hpp"
#include "octree/EptReader.hpp"

namespace traverse::gui {
namespace {

// The camera's view volume in world coordinates: the four side planes of the frustum and
// the eye's plane (VTK's near and far planes follow the props already shown, which would
// leave out the nodes not read yet).
octree::ViewVolume viewVolume(vtkRenderer* renderer, const int* size,
                              const Eigen::Vector3d& sceneOrigin) {
  vtkCamera* camera = renderer->GetActiveCamera();
  const double height = std::max(1, size[1]);
  double planes[24];
  camera->GetFrustumPlanes(std::max(1, size[0]) / height, planes);
  octree::ViewVolume view;
  double eye[3], direction[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(direction);
  view.eye = Eigen::Vector3d(eye[0], eye[1], eye[2]) + sceneOrigin;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d n(planes[4 * i], planes[4 * i + 1], planes[4 * i + 2]);
    view.planes[std::size_t(i)] << n, planes[4 * i + 3] - n.dot(sceneOrigin);
  }
  const Eigen::Vector3d forward(direction[0], direction[1], direction[2]);
  Eigen::Vector4d front;
  front << forward, -forward.dot(view.eye);
  if (camera->GetParallelProjection()) {  // everything before the near plane's eye counts
    front.w() += 1e9;
    view.parallel = true;
    view.pixelsPerMetre = height / (2.0 * camera->GetParallelScale());
  } else {
    view.pixelsPerRadian = height / (2.0 * std::tan(camera->GetViewAngle() * M_PI / 360.0));
  }
  view.planes[4] = view.planes[5] = front;
  return view;
}

}  // namespace

int CloudView::addOctree(std::shared_ptr<const octree::EptReader> reader) {
  const bool firstVisible = renderedPointCount() == 0;
  const Eigen::Vector3d centre = 0.5 * (reader->info().bounds.min + reader->info().bounds.max);
  if (impl_->layers.empty()) impl_->sceneOrigin = centre;
  if (impl_->renderSoon == nullptr) {
    impl_->renderSoon = new QTimer(this);
    impl_->renderSoon->setSingleShot(true);
    impl_->renderSoon->setInterval(100);  // at most ~10 frames a second from arriving tiles
    connect(impl_->renderSoon, &QTimer::timeout, this, [this] {
      if (!impl_->interacting) render();  // while moving, the interactor renders anyway
    });
    impl_->renderer->AddObserver(vtkCommand::StartEvent, this, &CloudView::refreshOctrees);
  }
  Impl::Layer layer;
  auto empty = std::make_shared<PointCloud>();
  empty->origin = centre;
  layer.cloud = empty;
  layer.shift = centre - impl_->sceneOrigin;
  layer.poly = makeCloudPoly(*layer.cloud, layer.shift.z());
  layer.mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  layer.mapper->SetInputData(layer.poly);
  layer.actor = vtkSmartPointer<vtkActor>::New();
  layer.actor->SetMapper(layer.mapper);
  impl_->renderer->AddActor(layer.actor);
  layer.octree = std::make_unique<OctreeLayer>(std::move(reader), impl_->renderer, layer.shift);
  layer.octree->setBudget(impl_->budget);
  OctreeLayer* octree = layer.octree.get();
  connect(octree, &OctreeLayer::tileArrived, this, [this](bool root) {
    if (root) updateColours();  // the colour range from the root's values
    if (!impl_->renderSoon->isActive()) impl_->renderSoon->start();
  });
  connect(octree, &OctreeLayer::problem, this, &CloudView::statusMessage);
  impl_->layers.push_back(std::move(layer));
  return shownLastLayer(firstVisible);
}

void CloudView::setPointBudget(const PointBudget& budget) {
  impl_->budget = budget;
  for (const auto& layer : impl_->layers) {
    if (layer.octree) layer.octree->setBudget(budget);
  }
  render();
}

PointBudget CloudView::pointBudget() const {
  return impl_->budget;
}

OctreeLayer* CloudView::octreeLayer(int id) const {
  return impl_->validId(id) ? impl_->layers[static_cast<std::size_t>(id)].octree.get() : nullptr;
}

// Before each frame: the nodes for this camera, and a clipping range that holds the whole
// indexed cloud (tiles arriving later must not fall behind the far plane).
void CloudView::refreshOctrees() {
  const octree::ViewVolume view =
      viewVolume(impl_->renderer, impl_->window->GetSize(), impl_->sceneOrigin);
  double bounds[6];
  const bool any = impl_->sceneBounds(bounds);  // before the updates, as the props stood
  for (const auto& layer : impl_->layers) {
    if (layer.octree && layer.visible) layer.octree->update(view, impl_->interacting);
  }
  if (any) impl_->renderer->ResetCameraClippingRange(bounds);
}

bool CloudView::Impl::sceneBounds(double bounds[6]) const {
  renderer->ComputeVisiblePropBounds(bounds);
  bool any = false;
  for (const auto& layer : layers) {
    if (!layer.octree || !layer.visible) continue;
    const Bounds b = layer.octree->sceneBounds();
    for (int a = 0; a < 3; ++a) {
      bounds[2 * a] = std::min(bounds[2 * a], b.min[a]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], b.max[a]);
    }
    any = true;
  }
  return any;
}

void CloudView::applyOctreeStyle() {
  const ColourMode mode = impl_->mode;
  const bool byCategory = categoricalColours(mode);
  const char* array = colourArrayName(mode);
  for (const auto& layer : impl_->layers) {
    if (!layer.octree) continue;
    TileStyle style;
    style.lut =
        byCategory ? static_cast<vtkScalarsToColors*>(impl_->categories.Get()) : impl_->lut.Get();
    style.array = layer.octree->hasArray(array) ? array : nullptr;
    style.pointSize = impl_->pointSize > 0 ? impl_->pointSize : automaticPointSize(1000000);
    style.clip = impl_->clipAbove ? impl_->clipPlane.Get() : nullptr;
    layer.octree->setStyle(style);
  }
}

// ResetCamera() sees only the props shown; an indexed cloud's box counts before its tiles do.
void CloudView::resetCameraToScene() {
  double bounds[6];
  impl_->sceneBounds(bounds);
  if (bounds[0] <= bounds[1]) {
    impl_->renderer->ResetCamera(bounds);
  } else {
    impl_->renderer->ResetCamera();
  }
}

}  // namespace traverse::gui
