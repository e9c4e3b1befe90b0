#include "CloudView.hpp"

#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <Eigen/Core>
#include <cstring>
#include <numeric>
#include <vector>

#include "ColourRange.hpp"
#include "core/PointCloud.hpp"

namespace traverse::gui {
namespace {

const char* arrayName(ColourMode mode) {
  switch (mode) {
    case ColourMode::Height: return "height";
    case ColourMode::Intensity: return "intensity";
    case ColourMode::Ring: return "ring";
  }
  return "height";
}

vtkSmartPointer<vtkFloatArray> floatArray(const char* name, std::size_t n) {
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return array;
}

// Points as float offsets from the cloud's origin: one copy of the position block.
vtkSmartPointer<vtkPoints> makePoints(const PointCloud& cloud) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed");
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(cloud.size()));
  if (!cloud.empty()) {
    std::memcpy(xyz->GetPointer(0), cloud.positions.data(), cloud.size() * 3 * sizeof(float));
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(xyz);
  return points;
}

// One vertex cell per point, built in one go (no per-point InsertNextCell).
vtkSmartPointer<vtkCellArray> makeVertices(std::size_t n) {
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(n));
  vtkIdType* ids = connectivity->GetPointer(0);
  std::iota(ids, ids + n, vtkIdType{0});
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(1, connectivity);
  return cells;
}

// Height is world z relative to the scene origin, so all layers share one scale.
void addScalars(vtkPointData* data, const PointCloud& cloud, double zShift) {
  const std::size_t n = cloud.size();
  auto height = floatArray("height", n);
  for (std::size_t i = 0; i < n; ++i) {
    height->SetValue(static_cast<vtkIdType>(i), static_cast<float>(cloud.positions[i].z() + zShift));
  }
  data->AddArray(height);
  if (cloud.intensity.size() == n && n > 0) {
    auto intensity = floatArray("intensity", n);
    std::memcpy(intensity->GetPointer(0), cloud.intensity.data(), n * sizeof(float));
    data->AddArray(intensity);
  }
  if (cloud.ring.size() == n && n > 0) {
    auto ring = floatArray("ring", n);
    for (std::size_t i = 0; i < n; ++i) ring->SetValue(static_cast<vtkIdType>(i), cloud.ring[i]);
    data->AddArray(ring);
  }
}

// 2 px points for real scans; sparse clouds (a few thousand points, e.g. a thinned LAS tile)
// get bigger points so they do not vanish in a full-screen view.
float pointSizeFor(std::size_t points) {
  if (points < 20000) return 4.0f;
  if (points < 200000) return 3.0f;
  return 2.0f;
}

}  // namespace

struct CloudView::Impl {
  struct Layer {
    vtkSmartPointer<vtkPolyData> poly;
    vtkSmartPointer<vtkPolyDataMapper> mapper;
    vtkSmartPointer<vtkActor> actor;
    bool visible = true;
  };

  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkLookupTable> lut;
  std::vector<Layer> layers;
  Eigen::Vector3d sceneOrigin = Eigen::Vector3d::Zero();
  ColourMode mode = ColourMode::Height;

  vtkFloatArray* scalars(const Layer& layer) const {
    return vtkFloatArray::SafeDownCast(layer.poly->GetPointData()->GetArray(arrayName(mode)));
  }
  bool validId(int id) const { return id >= 0 && static_cast<std::size_t>(id) < layers.size(); }
};

CloudView::CloudView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  const QColor bg = backgroundColour();
  impl_->renderer->SetBackground(bg.redF(), bg.greenF(), bg.blueF());
  impl_->window->AddRenderer(impl_->renderer);
  impl_->lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
  impl_->lut->SetNumberOfTableValues(256);
  impl_->lut->Build();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(impl_->widget);
}

CloudView::~CloudView() = default;

QColor CloudView::backgroundColour() { return QColor(30, 32, 38); }

int CloudView::addCloud(const PointCloud& cloud) {
  const bool firstVisible = renderedPointCount() == 0;
  if (impl_->layers.empty()) impl_->sceneOrigin = cloud.origin;
  const Eigen::Vector3d shift = cloud.origin - impl_->sceneOrigin;
  Impl::Layer layer;
  layer.poly = vtkSmartPointer<vtkPolyData>::New();
  layer.poly->SetPoints(makePoints(cloud));
  layer.poly->SetVerts(makeVertices(cloud.size()));
  addScalars(layer.poly->GetPointData(), cloud, shift.z());
  layer.mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  layer.mapper->SetInputData(layer.poly);
  layer.mapper->SetLookupTable(impl_->lut);
  layer.mapper->UseLookupTableScalarRangeOn();
  layer.mapper->SetScalarModeToUsePointFieldData();
  layer.actor = vtkSmartPointer<vtkActor>::New();
  layer.actor->SetMapper(layer.mapper);
  layer.actor->SetPosition(shift.x(), shift.y(), shift.z());
  layer.actor->GetProperty()->SetPointSize(pointSizeFor(cloud.size()));
  layer.actor->GetProperty()->SetColor(0.8, 0.8, 0.8);  // when the field is absent
  impl_->renderer->AddActor(layer.actor);
  impl_->layers.push_back(layer);
  updateColours();
  const int id = static_cast<int>(impl_->layers.size() - 1);
  // A survey is read best from above at an angle: the top view of a room shows its ceiling.
  if (firstVisible) {
    setViewDirection(ViewDirection::Iso);
  } else {
    render();
  }
  return id;
}

void CloudView::removeAll() {
  impl_->renderer->RemoveAllViewProps();
  impl_->layers.clear();
  render();
}

void CloudView::setLayerVisible(int id, bool visible) {
  if (!impl_->validId(id)) return;
  auto& layer = impl_->layers[static_cast<std::size_t>(id)];
  layer.visible = visible;
  layer.actor->SetVisibility(visible);
  updateColours();
  render();
}

void CloudView::setColourMode(ColourMode mode) {
  impl_->mode = mode;
  updateColours();
  render();
}

ColourMode CloudView::colourMode() const { return impl_->mode; }

bool CloudView::anyLayerHas(ColourMode mode) const {
  for (const auto& layer : impl_->layers) {
    if (layer.poly->GetPointData()->GetArray(arrayName(mode)) != nullptr) return true;
  }
  return false;
}

void CloudView::updateColours() {
  ColourRange range;
  for (const auto& layer : impl_->layers) {
    vtkFloatArray* values = impl_->scalars(layer);
    layer.mapper->SetScalarVisibility(values != nullptr);
    if (values != nullptr) layer.mapper->SelectColorArray(arrayName(impl_->mode));
    if (values != nullptr && layer.visible) {
      range.add(values->GetPointer(0), static_cast<std::size_t>(values->GetNumberOfValues()));
    }
  }
  const auto [low, high] = range.range();
  impl_->lut->SetTableRange(low, high);
}

void CloudView::resetView() {
  impl_->renderer->ResetCamera();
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
  impl_->renderer->ResetCamera();
  render();
}

std::size_t CloudView::layerCount() const { return impl_->layers.size(); }

std::size_t CloudView::layerPointCount(int id) const {
  if (!impl_->validId(id)) return 0;
  return static_cast<std::size_t>(impl_->layers[static_cast<std::size_t>(id)].poly->GetNumberOfPoints());
}

std::size_t CloudView::renderedPointCount() const {
  std::size_t total = 0;
  for (const auto& layer : impl_->layers) {
    if (layer.visible) total += static_cast<std::size_t>(layer.poly->GetNumberOfPoints());
  }
  return total;
}

void CloudView::render() { impl_->window->Render(); }

QImage CloudView::grabImage() {
  render();
  vtkNew<vtkWindowToImageFilter> filter;
  filter->SetInput(impl_->window);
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
    std::memcpy(result.scanLine(dims[1] - 1 - y), pixels + static_cast<std::ptrdiff_t>(y) * rowBytes,
                static_cast<std::size_t>(rowBytes));
  }
  return result;
}

}  // namespace traverse::gui
