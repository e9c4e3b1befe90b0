#include "PoseHighlight.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include <numeric>

#include "window/CloudView.hpp"
#include "window/ColourRange.hpp"

namespace traverse::gui {

struct PoseHighlight::Vtk {
  vtkWeakPointer<vtkRenderer> renderer;  // the view's; null once the view is gone
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkActor> actor;
};

PoseHighlight::PoseHighlight(CloudView* view) : view_(view), vtk_(std::make_unique<Vtk>()) {
  vtk_->renderer = view->renderer();
  vtkPolyData* poly_ = vtk_->poly;
  vtkPolyDataMapper* mapper_ = vtk_->mapper;
  vtkLookupTable* lut_ = vtk_->lut;
  vtkActor* actor_ = vtk_->actor;
  lut_->SetHueRange(0.667, 0.0);
  lut_->SetNumberOfTableValues(256);
  lut_->Build();
  mapper_->SetInputData(poly_);
  mapper_->SetLookupTable(lut_);
  mapper_->UseLookupTableScalarRangeOn();
  mapper_->SetScalarModeToUsePointFieldData();
  mapper_->SelectColorArray("height");
  // Drawn in front of the coincident points of the full cloud.
  mapper_->SetRelativeCoincidentTopologyPointOffsetParameter(-4.0);
  actor_->SetMapper(mapper_);
  actor_->SetVisibility(false);
}

PoseHighlight::~PoseHighlight() {
  // Not through view_: the view may be half destroyed (its renderer gone, the QPointer not yet
  // cleared). The weak pointer is null once the renderer is deleted.
  if (vtkRenderer* renderer = vtk_->renderer) renderer->RemoveActor(vtk_->actor);
}

void PoseHighlight::clear() {
  vtk_->actor->SetVisibility(false);
  points_ = 0;
}

void PoseHighlight::show(const SlamResultData& result, const std::vector<int>& nodes,
                         bool alone) {
  if (view_ == nullptr || vtk_->renderer == nullptr) return;
  const PointCloud& cloud = result.cloud;
  std::size_t total = 0;
  for (int n : nodes) total += result.nodes[static_cast<std::size_t>(n)].pointCount;
  if (total == 0) {
    clear();
    return;
  }
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(total));
  vtkNew<vtkFloatArray> height;
  height->SetName("height");
  height->SetNumberOfTuples(static_cast<vtkIdType>(total));
  const Eigen::Vector3d shift = cloud.origin - view_->sceneOrigin();
  vtkIdType out = 0;
  for (int n : nodes) {
    const PoseNode& node = result.nodes[static_cast<std::size_t>(n)];
    for (std::size_t i = node.firstPoint; i < node.firstPoint + node.pointCount; ++i, ++out) {
      const Eigen::Vector3f& p = cloud.positions[i];
      xyz->SetTuple3(out, p.x(), p.y(), p.z());
      height->SetValue(out, static_cast<float>(p.z() + shift.z()));
    }
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  vtkNew<vtkIdTypeArray> ids;
  ids->SetNumberOfValues(static_cast<vtkIdType>(total));
  std::iota(ids->GetPointer(0), ids->GetPointer(0) + total, vtkIdType{0});
  vtkNew<vtkCellArray> verts;
  verts->SetData(1, ids);
  vtkPolyData* poly_ = vtk_->poly;
  vtkPolyDataMapper* mapper_ = vtk_->mapper;
  vtkActor* actor_ = vtk_->actor;
  poly_->Initialize();
  poly_->SetPoints(points);
  poly_->SetVerts(verts);
  poly_->GetPointData()->AddArray(height);
  ColourRange range;
  range.add(height->GetPointer(0), total);
  const auto [low, high] = range.range();
  vtk_->lut->SetTableRange(low, high);
  mapper_->SetScalarVisibility(alone);
  actor_->GetProperty()->SetColor(kColour[0], kColour[1], kColour[2]);
  actor_->GetProperty()->SetPointSize(alone ? 3.0f : 4.0f);
  actor_->SetPosition(shift.x(), shift.y(), shift.z());
  actor_->SetVisibility(true);
  if (!vtk_->renderer->HasViewProp(actor_)) vtk_->renderer->AddActor(actor_);
  points_ = total;
}

}  // namespace traverse::gui
