#include "ChangeBoxes.hpp"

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

struct ChangeBoxes::Vtk {
  vtkNew<vtkActor> boxes;
  vtkNew<vtkActor> selected;
};

namespace {

struct Lines {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkUnsignedCharArray> colours;
  Lines() { colours->SetNumberOfComponents(3); }

  void segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const QColor& c) {
    const vtkIdType ids[2] = {points->InsertNextPoint(a.data()), points->InsertNextPoint(b.data())};
    cells->InsertNextCell(2, ids);
    const unsigned char rgb[3] = {static_cast<unsigned char>(c.red()),
                                  static_cast<unsigned char>(c.green()),
                                  static_cast<unsigned char>(c.blue())};
    colours->InsertNextTypedTuple(rgb);
  }
  // The 12 edges of the box [lo, hi], in VTK coordinates (world - scene origin).
  void box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const QColor& c) {
    auto corner = [&](int k) {
      return Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                             k & 4 ? hi.z() : lo.z());
    };
    for (int k = 0; k < 8; ++k) {
      for (int bit : {1, 2, 4}) {
        if ((k & bit) == 0) segment(corner(k), corner(k | bit), c);
      }
    }
  }
  void into(vtkActor* actor) {
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetLines(cells);
    poly->GetCellData()->SetScalars(colours);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(poly);
    mapper->SetScalarModeToUseCellData();
    actor->SetMapper(mapper);
  }
};

}  // namespace

QColor ChangeBoxes::colourOf(changes::ChangeClass c) {
  switch (c) {
    case changes::ChangeClass::Added:
      return {40, 200, 60};
    case changes::ChangeClass::Removed:
      return {230, 40, 40};
    case changes::ChangeClass::Moved:
      return {255, 150, 20};
    case changes::ChangeClass::Unobserved:
      return {150, 150, 150};
  }
  return {150, 150, 150};
}

ChangeBoxes::ChangeBoxes(CloudView* view) : overlay_(view), vtk_(std::make_unique<Vtk>()) {
  vtk_->boxes->GetProperty()->SetLineWidth(2);
  vtk_->selected->GetProperty()->SetLineWidth(5);
  vtk_->boxes->PickableOff();
  vtk_->selected->PickableOff();
}

ChangeBoxes::~ChangeBoxes() = default;

void ChangeBoxes::clear() {
  boxes_ = 0;
  changes_.clear();
  overlay_.hideAll();
}

void ChangeBoxes::show(const std::vector<changes::Change>& list) {
  clear();
  CloudView* view = overlay_.view();
  if (view == nullptr) return;
  changes_ = list;
  const Eigen::Vector3d o = view->sceneOrigin();
  Lines lines;
  for (const auto& c : changes_) {
    const QColor colour = colourOf(c.changeClass);
    lines.box(c.min - o, c.max - o, colour);
    ++boxes_;
    if (c.changeClass == changes::ChangeClass::Moved) {
      lines.box(c.fromMin - o, c.fromMax - o, colour.darker(150));
      lines.segment(0.5 * (c.fromMin + c.fromMax) - o, 0.5 * (c.min + c.max) - o, colour);
      ++boxes_;
    }
  }
  lines.into(vtk_->boxes);
  overlay_.show(vtk_->boxes);
  view->render();
}

void ChangeBoxes::select(int index) {
  CloudView* view = overlay_.view();
  if (view == nullptr) return;
  overlay_.hide(vtk_->selected);
  if (index >= 0 && static_cast<std::size_t>(index) < changes_.size()) {
    const auto& c = changes_[static_cast<std::size_t>(index)];
    const Eigen::Vector3d o = view->sceneOrigin();
    Lines lines;
    lines.box(c.min - o, c.max - o, Qt::white);
    lines.into(vtk_->selected);
    overlay_.show(vtk_->selected);
  }
  view->render();
}

}  // namespace traverse::gui
