#include "ModelOverlay.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkUnsignedCharArray.h>

#include "window/CloudView.hpp"

namespace traverse::gui {

struct ModelOverlay::Vtk {
  vtkNew<vtkActor> model;
};

namespace {

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

ModelOverlay::ModelOverlay(CloudView* view) : overlay_(view), vtk_(std::make_unique<Vtk>()) {
  vtk_->model->GetProperty()->SetOpacity(0.55);
  vtk_->model->PickableOff();  // picks go to the points under it
}

ModelOverlay::~ModelOverlay() = default;

void ModelOverlay::clear() {
  triangles_ = 0;
  overlay_.hideAll();
  if (CloudView* view = overlay_.view()) view->render();
}

void ModelOverlay::show(const std::vector<mesh::TriangleMesh>& meshes) {
  overlay_.hideAll();
  triangles_ = 0;
  CloudView* view = overlay_.view();
  if (view == nullptr) return;
  const Eigen::Vector3d o = view->sceneOrigin();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  for (const auto& m : meshes) {
    if (startsWith(m.name, "Ceiling")) continue;
    unsigned char rgb[3] = {150, 170, 200};                        // walls
    if (startsWith(m.name, "Column")) rgb[0] = 240, rgb[1] = 150, rgb[2] = 40;
    if (startsWith(m.name, "Floor")) rgb[0] = 215, rgb[1] = 195, rgb[2] = 150;
    const vtkIdType first = points->GetNumberOfPoints();
    for (const auto& v : m.vertices) {
      const Eigen::Vector3d p = v - o;  // VTK coordinates
      points->InsertNextPoint(p.data());
    }
    for (const auto& t : m.triangles) {
      const vtkIdType ids[3] = {first + t.x(), first + t.y(), first + t.z()};
      cells->InsertNextCell(3, ids);
      colours->InsertNextTypedTuple(rgb);
      ++triangles_;
    }
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(cells);
  poly->GetCellData()->SetScalars(colours);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->SetScalarModeToUseCellData();
  vtk_->model->SetMapper(mapper);
  overlay_.show(vtk_->model);
  view->render();
}

}  // namespace traverse::gui
