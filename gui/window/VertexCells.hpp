#pragma once
// One vertex cell per point 0..n-1: how a cloud's points become drawable (implemented in
// ViewOverlay.cpp). Include from .cpp files only (VTK).
#include <vtkCellArray.h>
#include <vtkSmartPointer.h>

namespace traverse::gui {

vtkSmartPointer<vtkCellArray> vertexCells(vtkIdType n);

}  // namespace traverse::gui
