#include "CloudView.hpp"

#include <QVBoxLayout>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkEDLShading.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLRenderer.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderStepsPass.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "CloudPoly.hpp"
#include "CloudViewImpl.hpp"
#include "VertexCells.hpp"
#include "ColourRange.hpp"

namespace traverse::gui {
namespace {

constexpr int kCategoryColours = 64;

vtkSmartPointer<vtkFloatArray> floatArray(const char* name, std::size_t n) {
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return array;
}

// VTK reads the cloud's float positions in place (the layer keeps the cloud alive).
vtkSmartPointer<vtkPoints> makePoints(const PointCloud& cloud) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed");
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  if (!cloud.empty()) {
    auto* data = const_cast<float*>(cloud.positions.front().data());
    xyz->SetArray(data, static_cast<vtkIdType>(cloud.size() * 3), 1 /* VTK does not free */);
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(xyz);
  return points;
}

template <class T, class F>
void addField(vtkPointData* data, const char* name, const std::vector<T>& values, std::size_t n,
              F&& toFloat) {
  if (values.size() != n || n == 0) return;
  auto array = floatArray(name, n);
  float* out = array->GetPointer(0);
  for (std::size_t i = 0; i < n; ++i) out[i] = toFloat(values[i]);
  data->AddArray(array);
}

float categoryOf(long long id) {
  return id < 0 ? 0.0f : static_cast<float>(1 + id % kCategoryColours);
}

// Height is world z relative to the scene origin, so all layers share one scale.
void addScalars(vtkPointData* data, const PointCloud& cloud, double zShift) {
  const std::size_t n = cloud.size();
  auto height = floatArray("height", n);
  for (std::size_t i = 0; i < n; ++i) {
    height->SetValue(static_cast<vtkIdType>(i),
                     static_cast<float>(cloud.positions[i].z() + zShift));
  }
  data->AddArray(height);
  addField(data, "intensity", cloud.intensity, n, [](float v) { return v; });
  addField(data, "ring", cloud.ring, n, [](std::uint16_t v) { return float(v); });
  addField(data, "pose", cloud.poseId, n, [](std::uint32_t v) { return categoryOf(v); });
  addField(data, "plane", cloud.planeId, n, [](std::int32_t v) { return categoryOf(v); });
  addField(data, "label", cloud.label, n, [](std::uint16_t v) { return categoryOf(v); });
}

// About `count` points drawn evenly at random (one per stride, jittered): no visible pattern.
std::shared_ptr<PointCloud> randomSubset(const PointCloud& cloud, std::size_t count) {
  auto sample = std::make_shared<PointCloud>();
  sample->origin = cloud.origin;
  const double stride = static_cast<double>(cloud.size()) / static_cast<double>(count);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  sample->reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>((static_cast<double>(k) + jitter(rng)) * stride);
    sample->pushFrom(cloud, std::min(i, cloud.size() - 1));
  }
  return sample;
}

}  // namespace

vtkSmartPointer<vtkPolyData> makeCloudPoly(const PointCloud& cloud, double zShift) {
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(makePoints(cloud));
  poly->SetVerts(vertexCells(cloud.size()));
  addScalars(poly->GetPointData(), cloud, zShift);
  return poly;
}

const char* colourArrayName(ColourMode mode) {
  switch (mode) {
    case ColourMode::Height: return "height";
    case ColourMode::Intensity: return "intensity";
    case ColourMode::Ring: return "ring";
    case ColourMode::Pose: return "pose";
    case ColourMode::Plane: return "plane";
    case ColourMode::Label: return "label";
    case ColourMode::Distance: return "distance";
  }
  return "height";
}

bool categoricalColours(ColourMode mode) {
  return mode == ColourMode::Pose || mode == ColourMode::Plane || mode == ColourMode::Label;
}

// 2 px points for real scans; sparse clouds (a few thousand points, e.g. a thinned LAS tile)
// get bigger points so they do not vanish in a full-screen view.
float automaticPointSize(std::size_t points) {
  if (points < 20000) return 4.0f;
  if (points < 200000) return 3.0f;
  return 2.0f;
}

CloudView::CloudView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  // No multisampling: in software GL (Mesa llvmpipe) a 4x multisampled frame buffer cost
  // 130 ms a frame before any point was drawn, and twice the time per point; 2-px points
  // gain nothing visible from it.
  impl_->window->SetMultiSamples(0);
  impl_->widget->setRenderWindow(impl_->window);
  const QColor bg = backgroundColour();
  impl_->renderer->SetBackground(bg.redF(), bg.greenF(), bg.blueF());
  impl_->window->AddRenderer(impl_->renderer);
  impl_->lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
  impl_->lut->SetNumberOfTableValues(256);
  impl_->lut->Build();
  impl_->categories->SetNumberOfTableValues(kCategoryColours + 1);
  impl_->categories->SetTableRange(0, kCategoryColours);
  impl_->categories->SetTableValue(0, 0.55, 0.55, 0.55);  // none (plane -1)
  for (int k = 0; k < kCategoryColours; ++k) {  // hues spaced by the golden angle, 3 shades
    const QColor c = QColor::fromHsvF(std::fmod(k * 0.618034, 1.0), k % 3 == 1 ? 0.5 : 0.8,
                                      k % 3 == 2 ? 0.75 : 0.95);
    impl_->categories->SetTableValue(k + 1, c.redF(), c.greenF(), c.blueF());
  }
  impl_->distanceLut->SetHueRange(0.667, 0.0);
  impl_->distanceLut->SetNumberOfTableValues(256);
  impl_->distanceLut->SetNanColor(0.55, 0.55, 0.55, 1.0);
  impl_->distanceLut->Build();
  impl_->colourBar->SetLookupTable(impl_->distanceLut);
  impl_->colourBar->SetTitle("distance\n[m]");
  impl_->colourBar->SetNumberOfLabels(6);
  impl_->colourBar->SetLabelFormat("%.3g");
  impl_->colourBar->SetPosition(0.88, 0.1);
  impl_->colourBar->SetWidth(0.1);
  impl_->colourBar->SetHeight(0.8);
  impl_->colourBar->UnconstrainedFontSizeOn();
  impl_->colourBar->GetTitleTextProperty()->SetFontSize(14);
  impl_->colourBar->GetLabelTextProperty()->SetFontSize(12);
  impl_->colourBar->SetVisibility(false);
  impl_->renderer->AddActor2D(impl_->colourBar);
  impl_->clipPlane->SetNormal(0, 0, -1);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  style->AddObserver(vtkCommand::StartInteractionEvent, this, &CloudView::startInteraction);
  style->AddObserver(vtkCommand::EndInteractionEvent, this, &CloudView::endInteraction);
  impl_->window->GetInteractor()->SetInteractorStyle(style);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(impl_->widget);
}

CloudView::~CloudView() = default;

QColor CloudView::backgroundColour() { return QColor(30, 32, 38); }

int CloudView::addCloud(const PointCloud& cloud) {
  const bool firstVisible = renderedPointCount() == 0;
  if (impl_->layers.empty()) impl_->sceneOrigin = cloud.origin;
  Impl::Layer layer;
  layer.cloud = std::make_shared<const PointCloud>(cloud);
  layer.shift = cloud.origin - impl_->sceneOrigin;
  layer.poly = makeCloudPoly(*layer.cloud, layer.shift.z());
  if (impl_->lodThreshold > 0 && cloud.size() > impl_->lodThreshold) {
    layer.sample = randomSubset(*layer.cloud, impl_->lodThreshold);
    layer.samplePoly = makeCloudPoly(*layer.sample, layer.shift.z());
  }
  layer.mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  layer.mapper->SetInputData(layer.poly);
  layer.mapper->UseLookupTableScalarRangeOn();
  layer.mapper->SetScalarModeToUsePointFieldData();
  if (impl_->clipAbove) layer.mapper->AddClippingPlane(impl_->clipPlane);
  layer.actor = vtkSmartPointer<vtkActor>::New();
  layer.actor->SetMapper(layer.mapper);
  layer.actor->SetPosition(layer.shift.x(), layer.shift.y(), layer.shift.z());
  layer.actor->GetProperty()->SetPointSize(
      impl_->pointSize > 0 ? impl_->pointSize : automaticPointSize(cloud.size()));
  layer.actor->GetProperty()->SetColor(0.8, 0.8, 0.8);  // when the field is absent
  impl_->renderer->AddActor(layer.actor);
  impl_->layers.push_back(std::move(layer));
  return shownLastLayer(firstVisible);
}

int CloudView::shownLastLayer(bool firstVisible) {
  updateColours();
  const int id = static_cast<int>(impl_->layers.size() - 1);
  if (firstVisible) {
    setViewDirection(ViewDirection::Iso);
  } else {
    render();
  }
  return id;
}

bool CloudView::replaceCloud(int id, const PointCloud& cloud) {
  if (!impl_->validId(id) || impl_->layers[static_cast<std::size_t>(id)].octree) return false;
  auto& layer = impl_->layers[static_cast<std::size_t>(id)];
  layer.cloud = std::make_shared<const PointCloud>(cloud);
  layer.shift = cloud.origin - impl_->sceneOrigin;
  layer.poly = makeCloudPoly(*layer.cloud, layer.shift.z());
  layer.sample.reset();
  layer.samplePoly = nullptr;
  if (impl_->lodThreshold > 0 && cloud.size() > impl_->lodThreshold) {
    layer.sample = randomSubset(*layer.cloud, impl_->lodThreshold);
    layer.samplePoly = makeCloudPoly(*layer.sample, layer.shift.z());
  }
  layer.showingSample = false;
  layer.mapper->SetInputData(layer.poly);
  layer.actor->SetPosition(layer.shift.x(), layer.shift.y(), layer.shift.z());
  if (impl_->pointSize <= 0) {
    layer.actor->GetProperty()->SetPointSize(automaticPointSize(cloud.size()));
  }
  updateColours();
  render();
  return true;
}

void CloudView::removeAll() {
  for (const auto& layer : impl_->layers) impl_->renderer->RemoveActor(layer.actor);
  impl_->layers.clear();
  render();
}

void CloudView::setLayerVisible(int id, bool visible) {
  if (!impl_->validId(id)) return;
  auto& layer = impl_->layers[static_cast<std::size_t>(id)];
  layer.visible = visible;
  layer.actor->SetVisibility(visible);
  if (layer.octree) layer.octree->setVisible(visible);
  updateColours();
  render();
}

bool CloudView::layerVisible(int id) const {
  return impl_->validId(id) && impl_->layers[static_cast<std::size_t>(id)].visible;
}

const PointCloud* CloudView::layerCloud(int id) const {
  return impl_->validId(id) ? impl_->layers[static_cast<std::size_t>(id)].cloud.get() : nullptr;
}

void CloudView::setColourMode(ColourMode mode) {
  impl_->mode = mode;
  updateColours();
  render();
}

ColourMode CloudView::colourMode() const { return impl_->mode; }

bool CloudView::anyLayerHas(ColourMode mode) const {
  for (const auto& layer : impl_->layers) {
    if (layer.poly->GetPointData()->GetArray(colourArrayName(mode)) != nullptr) return true;
    if (layer.octree && layer.octree->hasArray(colourArrayName(mode))) return true;
  }
  return false;
}

void CloudView::updateColours() {
  ColourRange range;
  const bool byCategory = categoricalColours(impl_->mode);
  const bool byDistance = impl_->mode == ColourMode::Distance;
  bool distances = false;
  for (const auto& layer : impl_->layers) {
    auto* values = vtkFloatArray::SafeDownCast(
        layer.poly->GetPointData()->GetArray(colourArrayName(impl_->mode)));
    layer.mapper->SetScalarVisibility(values != nullptr);
    distances = distances || (values != nullptr && layer.visible);
    layer.mapper->SetLookupTable(byCategory   ? impl_->categories.Get()
                                 : byDistance ? impl_->distanceLut.Get()
                                              : impl_->lut.Get());
    if (values != nullptr) layer.mapper->SelectColorArray(colourArrayName(impl_->mode));
    if (values != nullptr && layer.visible && !byCategory && !byDistance) {
      range.add(values->GetPointer(0), static_cast<std::size_t>(values->GetNumberOfValues()));
    }
    if (layer.octree && layer.visible && !byCategory && !byDistance) {
      layer.octree->addRange(range, colourArrayName(impl_->mode));
    }
  }
  applyOctreeStyle();
  const auto [low, high] = range.range();
  impl_->lut->SetTableRange(low, high);
  impl_->colourBar->SetVisibility(byDistance && distances);
}

bool CloudView::setLayerPlanes(int id, const std::vector<std::int32_t>& planeId) {
  if (!impl_->validId(id)) return false;
  auto& layer = impl_->layers[static_cast<std::size_t>(id)];
  if (planeId.size() != layer.cloud->size()) return false;
  layer.poly->GetPointData()->RemoveArray("plane");
  addField(layer.poly->GetPointData(), "plane", planeId, planeId.size(),
           [](std::int32_t v) { return categoryOf(v); });
  updateColours();
  render();
  return true;
}

bool CloudView::setLayerDistances(int id, const std::vector<float>& distance, double low,
                                  double high) {
  if (!impl_->validId(id)) return false;
  auto& layer = impl_->layers[static_cast<std::size_t>(id)];
  if (distance.size() != layer.cloud->size()) return false;
  layer.poly->GetPointData()->RemoveArray("distance");
  addField(layer.poly->GetPointData(), "distance", distance, distance.size(),
           [](float v) { return v; });
  impl_->distanceLut->SetTableRange(low, high > low ? high : low + 1e-6);
  updateColours();
  render();
  return true;
}

std::optional<std::pair<double, double>> CloudView::colourBarRange() const {
  if (!impl_->colourBar->GetVisibility()) return std::nullopt;
  const double* range = impl_->distanceLut->GetTableRange();
  return std::pair{range[0], range[1]};
}

void CloudView::setPointSize(float pixels) {
  impl_->pointSize = std::max(0.0f, pixels);
  for (const auto& layer : impl_->layers) {
    layer.actor->GetProperty()->SetPointSize(
        impl_->pointSize > 0 ? impl_->pointSize : automaticPointSize(layer.cloud->size()));
  }
  applyOctreeStyle();
  render();
}

float CloudView::pointSize() const { return impl_->pointSize; }

void CloudView::setEyeDomeLighting(bool on) {
  impl_->edl = on;
  auto* renderer = vtkOpenGLRenderer::SafeDownCast(impl_->renderer);
  if (renderer == nullptr) return;
  if (on) {
    vtkNew<vtkRenderStepsPass> steps;
    vtkNew<vtkEDLShading> edl;
    edl->SetDelegatePass(steps);
    renderer->SetPass(edl);
  } else {
    renderer->SetPass(nullptr);
  }
  render();
}

bool CloudView::eyeDomeLighting() const { return impl_->edl; }

void CloudView::setClipAbove(std::optional<double> z) {
  impl_->clipAbove = z;
  if (z) impl_->clipPlane->SetOrigin(0, 0, *z - impl_->sceneOrigin.z());
  for (const auto& layer : impl_->layers) {
    layer.mapper->RemoveAllClippingPlanes();
    if (z) layer.mapper->AddClippingPlane(impl_->clipPlane);
  }
  applyOctreeStyle();
  render();
}

std::optional<double> CloudView::clipAbove() const { return impl_->clipAbove; }

void CloudView::setLodThreshold(std::size_t points) { impl_->lodThreshold = points; }
std::size_t CloudView::lodThreshold() const { return impl_->lodThreshold; }

void CloudView::setInteracting(bool interacting) {
  impl_->interacting = interacting;
  applyLod();
}

// While the camera moves and the visible layers exceed the threshold, layers with a subset
// draw it; otherwise every layer draws its full cloud.
void CloudView::applyLod() {
  const bool reduce = impl_->interacting && impl_->lodThreshold > 0 &&
                      renderedPointCount() > impl_->lodThreshold;
  for (auto& layer : impl_->layers) {
    const bool sample = reduce && layer.samplePoly != nullptr;
    if (sample == layer.showingSample) continue;
    layer.mapper->SetInputData(sample ? layer.samplePoly : layer.poly);
    layer.showingSample = sample;
  }
}

void CloudView::startInteraction() { setInteracting(true); }

void CloudView::endInteraction() {
  setInteracting(false);
  render();  // the full cloud once the camera stops
}

std::size_t CloudView::drawnPointCount() const {
  std::size_t total = 0;
  for (const auto& layer : impl_->layers) {
    if (!layer.visible) continue;
    if (layer.octree) {
      total += layer.octree->drawnPoints();
      continue;
    }
    const auto& poly = layer.showingSample ? layer.samplePoly : layer.poly;
    total += static_cast<std::size_t>(poly->GetNumberOfPoints());
  }
  return total;
}

void CloudView::resetView() {
  resetCameraToScene();
  render();
}

void CloudView::setViewDirection(ViewDirection direction) {
  Eigen::Vector3d toEye(0, 0, 1);
  Eigen::Vector3d up(0, 1, 0);
  switch (direction) {
    case ViewDirection::Top: break;
    case ViewDirection::Front: toEye = {0, -1, 0}; up = {0, 0, 1}; break;
    case ViewDirection::Side: toEye = {1, 0, 0}; up = {0, 0, 1}; break;
    case ViewDirection::Iso: toEye = Eigen::Vector3d(1, -1, 1).normalized(); up = {0, 0, 1}; break;
  }
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(toEye.x(), toEye.y(), toEye.z());
  camera->SetViewUp(up.x(), up.y(), up.z());
  resetCameraToScene();
  render();
}

std::size_t CloudView::layerCount() const { return impl_->layers.size(); }

std::size_t CloudView::layerPointCount(int id) const {
  if (!impl_->validId(id)) return 0;
  const auto& layer = impl_->layers[static_cast<std::size_t>(id)];
  return layer.octree ? static_cast<std::size_t>(layer.octree->totalPoints()) : layer.cloud->size();
}

std::size_t CloudView::renderedPointCount() const {
  std::size_t total = 0;
  for (const auto& layer : impl_->layers) {
    if (!layer.visible) continue;
    total += layer.octree ? static_cast<std::size_t>(layer.octree->totalPoints()) : layer.cloud->size();
  }
  return total;
}

Eigen::Vector3d CloudView::sceneOrigin() const { return impl_->sceneOrigin; }
QWidget* CloudView::renderWidget() const { return impl_->widget; }
vtkRenderer* CloudView::renderer() const { return impl_->renderer; }

void CloudView::render() { impl_->window->Render(); }

QImage CloudView::grabImage() {
  render();
  vtkNew<vtkWindowToImageFilter> filter;
  filter->SetInput(impl_->window);
  filter->ShouldRerenderOff();  // just rendered: a second render doubled the time
  filter->SetInputBufferTypeToRGB();
  filter->ReadFrontBufferOff();
  filter->Update();
  vtkImageData* image = filter->GetOutput();
  int dims[3] = {0, 0, 0};
  image->GetDimensions(dims);
  auto* pixels = static_cast<const uchar*>(image->GetScalarPointer());
  if (dims[0] <= 0 || dims[1] <= 0 || pixels == nullptr) return {};
  QImage result(dims[0], dims[1], QImage::Format_RGB888);
  const int rowBytes = dims[0] * 3;
  for (int y = 0; y < dims[1]; ++y) {  // VTK rows run bottom-up
    std::memcpy(result.scanLine(dims[1] - 1 - y),
                pixels + static_cast<std::ptrdiff_t>(y) * rowBytes,
                static_cast<std::size_t>(rowBytes));
  }
  return result;
}

}  // namespace traverse::gui
