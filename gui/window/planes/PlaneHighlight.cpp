#include "PlaneHighlight.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include <algorithm>

#include "window/CloudView.hpp"
#include "window/VertexCells.hpp"

namespace traverse::gui {

struct PlaneHighlight::Vtk {
  vtkNew<vtkActor> points;
  vtkNew<vtkActor> outlines;
};

namespace {

void setPoly(vtkActor* actor, vtkPoints* points, vtkCellArray* verts, vtkCellArray* lines) {
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  if (verts != nullptr) poly->SetVerts(verts);
  if (lines != nullptr) poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  actor->SetMapper(mapper);
}

}  // namespace

PlaneHighlight::PlaneHighlight(CloudView* view)
    : overlay_(view), vtk_(std::make_unique<Vtk>()) {
  vtk_->points->GetProperty()->SetColor(kHighlightColour[0], kHighlightColour[1],
                                        kHighlightColour[2]);
  vtk_->points->GetProperty()->SetPointSize(5);
  vtk_->outlines->GetProperty()->SetColor(1.0, 1.0, 1.0);
  vtk_->outlines->GetProperty()->SetLineWidth(3);
  vtk_->points->PickableOff();
  vtk_->outlines->PickableOff();
}

PlaneHighlight::~PlaneHighlight() = default;

void PlaneHighlight::clear() {
  points_ = 0;
  overlay_.hideAll();
}

void PlaneHighlight::show(const PointCloud& cloud, const segment::PlaneResult& result,
                          const std::vector<int>& ids) {
  clear();
  CloudView* view = overlay_.view();
  if (view == nullptr) return;
  if (ids.empty() || result.planeId.size() != cloud.size()) {
    view->render();
    return;
  }
  std::vector<bool> chosen(result.planes.size(), false);
  for (int id : ids) {
    if (id >= 0 && static_cast<std::size_t>(id) < chosen.size())
      chosen[static_cast<std::size_t>(id)] = true;
  }
  auto isChosen = [&](std::int32_t id) { return id >= 0 && chosen[static_cast<std::size_t>(id)]; };
  const auto total = static_cast<vtkIdType>(
      std::count_if(result.planeId.begin(), result.planeId.end(), isChosen));
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(total);
  vtkIdType out = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!isChosen(result.planeId[i])) continue;
    const Eigen::Vector3f& p = cloud.positions[i];
    xyz->SetTuple3(out++, p.x(), p.y(), p.z());
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  points_ = static_cast<std::size_t>(total);
  vtkNew<vtkPoints> corners;
  vtkNew<vtkCellArray> lines;
  for (const auto& plane : result.planes) {
    if (!chosen[static_cast<std::size_t>(plane.id)] || plane.hull.size() < 2) continue;
    const vtkIdType first = corners->GetNumberOfPoints();
    for (const auto& q : plane.hull) corners->InsertNextPoint(q.x(), q.y(), q.z());
    const auto n = static_cast<vtkIdType>(plane.hull.size());
    lines->InsertNextCell(n + 1);
    for (vtkIdType k = 0; k <= n; ++k) lines->InsertCellPoint(first + k % n);
  }
  setPoly(vtk_->points, points, vertexCells(static_cast<std::size_t>(total)), nullptr);
  setPoly(vtk_->outlines, corners, nullptr, lines);
  // Local offsets of the layer's cloud, placed like the layer (cloud origin - scene origin).
  const Eigen::Vector3d shift = cloud.origin - view->sceneOrigin();
  for (vtkActor* actor : {vtk_->points.Get(), vtk_->outlines.Get()}) {
    actor->SetPosition(shift.x(), shift.y(), shift.z());
    overlay_.show(actor);
  }
  view->render();
}

}  // namespace traverse::gui
