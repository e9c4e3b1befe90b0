#pragma once
// Points 0..n-1 as one poly-vertex cell with 32-bit ids (4 bytes a point): how a cloud's
// points become drawable, layers and overlays alike (implemented in ViewOverlay.cpp). Include
// from .cpp files only (VTK).
#include <vtkCellArray.h>
#include <vtkSmartPointer.h>

#include <cstddef>

namespace traverse::gui {

vtkSmartPointer<vtkCellArray> vertexCells(std::size_t n);

}  // namespace traverse::gui
