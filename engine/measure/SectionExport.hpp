#pragma once
// Section drawings: SVG, DXF and PLY.
//
// SVG: one user unit = 1 m in section coordinates (y up is drawn upwards: the drawing is
//   mirrored into SVG's y-down frame); the page size follows `scale` (1:scale, in mm).
//   Groups: <g id="points"> one <circle> per point written, <g id="walls"> one <line> per
//   wall, <g id="scale-bar"> a <line> of a round length with its <text>.
// DXF: ASCII R12 (AC1009): HEADER, TABLES (layer SECTION), ENTITIES with one POINT per point
//   written and one LINE per wall, all on layer SECTION, coordinates in metres; horizontal
//   sections at Z = z, vertical ones in their (along, z) plane at Z = 0.
// PLY: the section's 3D points (world frame, every field of the source) via writeCloudFile.
//
// `cell` > 0 writes one point per cell x cell square of the drawing (the first in it), so a
// dense slice stays a drawing a CAD tool opens; 0 writes every point.
#include <cstddef>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"

namespace traverse::measure {

struct DrawingOptions {
  double cell = 0.0;          // [m] thinning cell, 0: every point
  double scale = 100.0;       // SVG page scale 1:scale
  double pointRadius = 0.01;  // [m] SVG circle radius
};

struct DrawingSummary {
  std::size_t points = 0;  // point elements written
  std::size_t walls = 0;   // line elements written for walls
};

enum class SectionFormat { Svg, Dxf, Ply, Unknown };
SectionFormat sectionFormatFromExtension(const std::string& path);

Result<DrawingSummary> writeSectionSvg(const std::string& path, const Section& section,
                                       const std::vector<WallLine>& walls,
                                       const DrawingOptions& options = {});
Result<DrawingSummary> writeSectionDxf(const std::string& path, const Section& section,
                                       const std::vector<WallLine>& walls,
                                       const DrawingOptions& options = {});
Result<DrawingSummary> writeSectionPly(const std::string& path, const Section& section);
// By the extension of `path` (.svg, .dxf, .ply).
Result<DrawingSummary> writeSection(const std::string& path, const Section& section,
                                    const std::vector<WallLine>& walls,
                                    const DrawingOptions& options = {});

// The walls as JSON: {"section": {...}, "walls": [{from, to, length, direction, points,
// rms, spread}]} (the `traverse section --walls` file).
std::string wallsJson(const Section& section, const std::vector<WallLine>& walls);

}  // namespace traverse::measure
