#include "PoseHighlight.hpp"

#include <vtkActor.h>
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include "window/CloudView.hpp"
#include "window/VertexCells.hpp"
#include "window/ColourRange.hpp"

namespace traverse::gui {

struct PoseHighlight::Vtk {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkActor> actor;
};

PoseHighlight::PoseHighlight(CloudView* view) : overlay_(view), vtk_(std::make_unique<Vtk>()) {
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

PoseHighlight::~PoseHighlight() = default;

void PoseHighlight::clear() {
  vtk_->actor->SetVisibility(false);
  points_ = 0;
}

void PoseHighlight::show(const SlamResultData& result, const std::vector<int>& nodes,
                         bool alone) {
  CloudView* view = overlay_.view();
  if (view == nullptr) return;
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
  const Eigen::Vector3d shift = cloud.origin - view->sceneOrigin();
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
  vtkPolyData* poly_ = vtk_->poly;
  vtkPolyDataMapper* mapper_ = vtk_->mapper;
  vtkActor* actor_ = vtk_->actor;
  poly_->Initialize();
  poly_->SetPoints(points);
  poly_->SetVerts(vertexCells(total));
  poly_->GetPointData()->AddArray(height);
  ColourRange range;
  range.add(height->GetPointer(0), total);
  const auto [low, high] = range.range();
  vtk_->lut->SetTableRange(low, high);
  mapper_->SetScalarVisibility(alone);
  actor_->GetProperty()->SetColor(kHighlightColour[0], kHighlightColour[1],
                                  kHighlightColour[2]);
  actor_->GetProperty()->SetPointSize(alone ? 3.0f : 4.0f);
  actor_->SetPosition(shift.x(), shift.y(), shift.z());
  actor_->SetVisibility(true);
  overlay_.show(actor_);
  points_ = total;
}

}  // namespace traverse::gui
