#include "PlaneHighlight.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <algorithm>

#include "window/CloudView.hpp"

namespace traverse::gui {

struct PlaneHighlight::Vtk {
  vtkNew<vtkActor> points;
  vtkNew<vtkActor> outlines;
  vtkRenderer* renderer = nullptr;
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

PlaneHighlight::PlaneHighlight(CloudView* view) : view_(view), vtk_(std::make_unique<Vtk>()) {
  vtk_->renderer = view->renderer();
  vtk_->points->GetProperty()->SetColor(kColour[0], kColour[1], kColour[2]);
  vtk_->points->GetProperty()->SetPointSize(5);
  vtk_->outlines->GetProperty()->SetColor(1.0, 1.0, 1.0);
  vtk_->outlines->GetProperty()->SetLineWidth(3);
  vtk_->points->PickableOff();
  vtk_->outlines->PickableOff();
}

PlaneHighlight::~PlaneHighlight() {
  if (view_ != nullptr) clear();
}

void PlaneHighlight::clear() {
  points_ = 0;
  if (view_ == nullptr) return;
  vtk_->renderer->RemoveActor(vtk_->points);
  vtk_->renderer->RemoveActor(vtk_->outlines);
}

void PlaneHighlight::show(const PointCloud& cloud, const segment::PlaneResult& result,
                          const std::vector<int>& ids) {
  clear();
  if (view_ == nullptr || ids.empty() || result.planeId.size() != cloud.size()) {
    if (view_ != nullptr) view_->render();
    return;
  }
  std::vector<bool> chosen(result.planes.size(), false);
  for (int id : ids) {
    if (id >= 0 && static_cast<std::size_t>(id) < chosen.size())
      chosen[static_cast<std::size_t>(id)] = true;
  }
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t id = result.planeId[i];
    if (id < 0 || !chosen[static_cast<std::size_t>(id)]) continue;
    const Eigen::Vector3f& p = cloud.positions[i];
    const vtkIdType k = points->InsertNextPoint(p.x(), p.y(), p.z());
    verts->InsertNextCell(1, &k);
  }
  points_ = static_cast<std::size_t>(points->GetNumberOfPoints());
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
  setPoly(vtk_->points, points, verts, nullptr);
  setPoly(vtk_->outlines, corners, nullptr, lines);
  // Local offsets of the layer's cloud, placed like the layer (cloud origin - scene origin).
  const Eigen::Vector3d shift = cloud.origin - view_->sceneOrigin();
  for (vtkActor* actor : {vtk_->points.Get(), vtk_->outlines.Get()}) {
    actor->SetPosition(shift.x(), shift.y(), shift.z());
    vtk_->renderer->AddActor(actor);
  }
  view_->render();
}

}  // namespace traverse::gui
