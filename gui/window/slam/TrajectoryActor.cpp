#include "TrajectoryActor.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkNew.h>
#include <vtkWeakPointer.h>

#include <algorithm>

#include "PoseHighlight.hpp"
#include "window/CloudView.hpp"

namespace traverse::gui {
namespace {

constexpr unsigned char kMarker[3] = {255, 90, 200};  // magenta: apart from height colours
constexpr unsigned char kLine[3] = {255, 255, 255};

vtkSmartPointer<vtkActor> makeActor(vtkPolyData* data) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetVisibility(false);
  return actor;
}

}  // namespace

struct TrajectoryActor::Vtk {
  vtkNew<vtkPolyData> line;
  vtkNew<vtkPolyData> markers;
  vtkNew<vtkUnsignedCharArray> markerColours;
  vtkSmartPointer<vtkActor> lineActor = makeActor(line);
  vtkSmartPointer<vtkActor> markerActor = makeActor(markers);
  vtkNew<vtkRenderer> overlay;  // layer 1 of the view's window, sharing its camera
  vtkWeakPointer<vtkRenderWindow> window;  // the view's; null once the view is gone
};

TrajectoryActor::TrajectoryActor(CloudView* view) : view_(view), vtk_(std::make_unique<Vtk>()) {
  // The path runs through the cloud (at sensor height, under the ceiling): drawn in an
  // overlay layer so that no point hides it.
  vtkRenderer* main = view->renderer();
  vtk_->overlay->SetLayer(1);
  vtk_->overlay->InteractiveOff();
  vtk_->overlay->SetActiveCamera(main->GetActiveCamera());
  vtk_->overlay->AddActor(vtk_->lineActor);
  vtk_->overlay->AddActor(vtk_->markerActor);
  if (vtkRenderWindow* window = main->GetRenderWindow(); window != nullptr) {
    window->SetNumberOfLayers(std::max(2, window->GetNumberOfLayers()));
    window->AddRenderer(vtk_->overlay);
    vtk_->window = window;
  }
  vtk_->lineActor->GetProperty()->SetColor(kLine[0] / 255.0, kLine[1] / 255.0, kLine[2] / 255.0);
  vtk_->lineActor->GetProperty()->SetLineWidth(3.0f);
  vtk_->lineActor->GetMapper()->ScalarVisibilityOff();
  vtk_->markerActor->GetProperty()->SetPointSize(12.0f);
  vtk_->markerActor->GetProperty()->SetRenderPointsAsSpheres(true);
  vtk_->markerColours->SetName("colours");
  vtk_->markerColours->SetNumberOfComponents(3);
}

TrajectoryActor::~TrajectoryActor() {
  // Not through view_ (it may be half destroyed): the render window, held weakly, is null
  // once the view deleted it.
  if (vtkRenderWindow* window = vtk_->window; window != nullptr) {
    window->RemoveRenderer(vtk_->overlay);
  }
}

void TrajectoryActor::show(const SlamResultData& result) {
  if (view_ == nullptr) return;
  const Eigen::Vector3d origin = view_->sceneOrigin();
  std::vector<Eigen::Vector3d> path;
  for (const StampedPose& pose : result.trajectory.poses()) path.push_back(pose.translation);
  if (path.empty()) {
    for (const PoseNode& node : result.nodes) path.push_back(node.position);
  }
  vtkNew<vtkPoints> linePoints;
  vtkNew<vtkCellArray> lineCells;
  lineCells->InsertNextCell(static_cast<vtkIdType>(path.size()));
  for (const Eigen::Vector3d& p : path) {
    const Eigen::Vector3d q = p - origin;
    lineCells->InsertCellPoint(linePoints->InsertNextPoint(q.x(), q.y(), q.z()));
  }
  vtk_->line->Initialize();
  vtk_->line->SetPoints(linePoints);
  if (path.size() >= 2) vtk_->line->SetLines(lineCells);

  vtkNew<vtkPoints> markerPoints;
  vtkNew<vtkCellArray> markerCells;
  vtk_->markerColours->SetNumberOfTuples(static_cast<vtkIdType>(result.nodes.size()));
  for (const PoseNode& node : result.nodes) {
    const Eigen::Vector3d q = node.position - origin;
    const vtkIdType id = markerPoints->InsertNextPoint(q.x(), q.y(), q.z());
    markerCells->InsertNextCell(1, &id);
    vtk_->markerColours->SetTypedTuple(id, kMarker);
  }
  vtk_->markers->Initialize();
  vtk_->markers->SetPoints(markerPoints);
  vtk_->markers->SetVerts(markerCells);
  vtk_->markers->GetPointData()->SetScalars(vtk_->markerColours);
  selected_ = 0;
  ensureInView();
}

void TrajectoryActor::setSelected(const std::vector<int>& nodes) {
  const vtkIdType n = vtk_->markerColours->GetNumberOfTuples();
  for (vtkIdType i = 0; i < n; ++i) vtk_->markerColours->SetTypedTuple(i, kMarker);
  unsigned char highlight[3];
  for (int c = 0; c < 3; ++c) {
    highlight[c] = static_cast<unsigned char>(kHighlightColour[c] * 255.0);
  }
  selected_ = 0;
  for (int node : nodes) {
    if (node < 0 || node >= n) continue;
    vtk_->markerColours->SetTypedTuple(node, highlight);
    ++selected_;
  }
  vtk_->markerColours->Modified();
}

void TrajectoryActor::clear() {
  vtk_->lineActor->SetVisibility(false);
  vtk_->markerActor->SetVisibility(false);
  vtk_->line->Initialize();
  vtk_->markers->Initialize();
  selected_ = 0;
}

void TrajectoryActor::ensureInView() {
  vtk_->lineActor->SetVisibility(true);
  vtk_->markerActor->SetVisibility(true);
}

std::size_t TrajectoryActor::linePointCount() const {
  return static_cast<std::size_t>(vtk_->line->GetNumberOfPoints());
}

std::size_t TrajectoryActor::markerCount() const {
  return static_cast<std::size_t>(vtk_->markers->GetNumberOfPoints());
}

}  // namespace traverse::gui
