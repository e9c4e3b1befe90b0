#pragma once
// The floor plan as an SVG drawing at a scale (issue 14 item 4). One user unit is one
// millimetre of paper: at 1:scale a plan metre is 1000 / scale units, the page's width and
// height are given in mm (so it prints to scale) and the viewBox is the plan's extent plus a
// 1.5 m margin, in those millimetres. North (the plan's +y) is up. Groups per layer, as the
// DXF's (bim/PlanDxf.hpp):
//   <g id="walls">       per wall a filled <polygon class="wall" id="wall-K"> of its outline
//                        (start - n t/2, end - n t/2, end + n t/2, start + n t/2; openings not
//                        cut), with data-length [m]
//   <g id="openings">    per opening a white <rect>-like <polygon class="opening"> across the
//                        wall over its width (data-kind door|window|passage) and, for a door,
//                        its leaf and swing (<path class="swing">), for a window its pane line
//   <g id="rooms">       per room a <polygon class="room"> and <text class="room-name"> with
//                        its name and area ("Lab 71.50 m²") at its centroid
//   <g id="dimensions">  per wall a <line class="dimension"> parallel to it, 0.5 m off its face
//                        on the side away from the plan's centre (outer walls are dimensioned
//                        outside), ticks at its ends and its length as <text> (3 decimals)
// Text heights are paper sizes (2.5 mm names, 1.8 mm dimensions) whatever the scale.
#include <cstddef>
#include <string>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"

namespace traverse::bim {

struct SvgSettings {
  double scale = 100.0;  // 1:scale, > 0
};

struct SvgSummary {
  std::size_t walls = 0, openings = 0, rooms = 0, dimensions = 0;  // per layer, its elements
  double width = 0, height = 0;                                    // [mm] the page
};

// The SVG text; an Invalid error for a scale not above 0 or a plan without a wall.
Result<std::string> planToSvg(const FloorPlan& plan, const SvgSettings& settings = {},
                              SvgSummary* summary = nullptr);

}  // namespace traverse::bim
