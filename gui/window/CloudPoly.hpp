#pragma once
// The VTK data CloudView draws for a cloud, shared with the indexed-cloud layer (octree/).
#include <vtkSmartPointer.h>

#include <cstddef>

class vtkPolyData;

namespace traverse {
struct PointCloud;
}

namespace traverse::gui {

enum class ColourMode;  // CloudView.hpp

// Points (read in place from `cloud`, which must outlive the result), one vertex cell and the
// colouring arrays: "height" (z + zShift [m]), and "intensity", "ring", "pose", "plane",
// "label" where the cloud has them. Any thread (touches no shared VTK state).
vtkSmartPointer<vtkPolyData> makeCloudPoly(const PointCloud& cloud, double zShift);

// The point array a colour mode colours by ("height", "intensity", ...), and whether the
// mode's values are categories (pose, plane, label: one colour per id).
const char* colourArrayName(ColourMode mode);
bool categoricalColours(ColourMode mode);

// The automatic point size [px] for a layer of `points` points.
float automaticPointSize(std::size_t points);

}  // namespace traverse::gui
