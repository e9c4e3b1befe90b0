#include "ViewOverlay.hpp"

#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkTypeInt32Array.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include <QPointer>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "CloudView.hpp"
#include "VertexCells.hpp"

namespace traverse::gui {

struct ViewOverlay::Held {
  QPointer<CloudView> view;
  vtkWeakPointer<vtkRenderer> renderer;
  std::vector<vtkSmartPointer<vtkActor>> shown;
};

ViewOverlay::ViewOverlay(CloudView* view) : held_(std::make_unique<Held>()) {
  held_->view = view;
  held_->renderer = view->renderer();
}

ViewOverlay::~ViewOverlay() { hideAll(); }

CloudView* ViewOverlay::view() const {
  return held_->renderer != nullptr ? held_->view.data() : nullptr;
}

void ViewOverlay::show(vtkActor* actor) {
  vtkRenderer* renderer = held_->renderer;
  if (renderer == nullptr) return;
  auto& shown = held_->shown;
  if (std::find(shown.begin(), shown.end(), actor) == shown.end()) shown.emplace_back(actor);
  if (!renderer->HasViewProp(actor)) renderer->AddActor(actor);
}

void ViewOverlay::hide(vtkActor* actor) {
  auto& shown = held_->shown;
  const auto it = std::find(shown.begin(), shown.end(), actor);
  if (it == shown.end()) return;
  if (vtkRenderer* renderer = held_->renderer) renderer->RemoveActor(actor);
  shown.erase(it);
}

void ViewOverlay::hideAll() {
  if (vtkRenderer* renderer = held_->renderer) {
    for (const auto& actor : held_->shown) renderer->RemoveActor(actor);
  }
  held_->shown.clear();
}

vtkSmartPointer<vtkCellArray> vertexCells(std::size_t n) {
  vtkNew<vtkTypeInt32Array> offsets;
  offsets->SetNumberOfValues(n > 0 ? 2 : 1);
  offsets->SetValue(0, 0);
  if (n > 0) offsets->SetValue(1, static_cast<std::int32_t>(n));
  vtkNew<vtkTypeInt32Array> connectivity;
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(n));
  std::int32_t* ids = connectivity->GetPointer(0);
  std::iota(ids, ids + n, std::int32_t{0});
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  return cells;
}

}  // namespace traverse::gui
