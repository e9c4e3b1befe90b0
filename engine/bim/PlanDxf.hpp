#pragma once
// The floor plan as a 2-D DXF drawing (ASCII R12, AC1009; metres, the plan's frame, Z = 0):
//   WALLS       each wall's outline (4 LINEs: its faces and ends, openings not cut)
//   OPENINGS    per opening a LINE along the wall's axis over its width and one across the
//               wall at each of its edges
//   ROOMS       each room's polygon as LINEs
//   DIMENSIONS  per wall a LINE parallel to it, 0.5 m off its +normal side, with its length
//               as TEXT (not R12 DIMENSION entities)
//   TEXT        per room its name and its area ("Room 1 71.53 m2") at its centroid
#include <cstddef>
#include <string>

#include "bim/FloorPlan.hpp"

namespace traverse::bim {

struct DxfSummary {
  std::size_t walls = 0, openings = 0, rooms = 0, dimensions = 0, texts = 0;  // LINEs / TEXTs
};

// The DXF text; `summary` (optional) gets the count of entities per layer.
std::string planToDxf(const FloorPlan& plan, DxfSummary* summary = nullptr);

}  // namespace traverse::bim
