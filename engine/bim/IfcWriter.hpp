#pragma once
// IFC4 building model of a floor plan (issue 14 item 2), written by our own small STEP writer
// (docs/ifc.md says why not IFC++):
//   IfcProject (SI units: metre, square and cubic metre, radian) / IfcSite / IfcBuilding /
//   IfcBuildingStorey per storey; per wall an IfcWall with local X along its axis, an 'Axis'
//   (IfcPolyline, Curve2D) and a 'Body' (IfcExtrudedAreaSolid of a closed
//   IfcArbitraryClosedProfileDef) representation and an IfcMaterialLayerSetUsage of its
//   thickness; per opening an IfcOpeningElement 10 cm deeper than the wall (5 cm each side) +
//   IfcRelVoidsElement, and an IfcDoor / IfcWindow (passages have none) with its overall
//   width and height + IfcRelFillsElement; IfcSlab floor and ceiling per room; IfcColumn;
//   IfcSpace per room, aggregated under the storey, with an IfcElementQuantity (area,
//   perimeter, height, volume). GlobalIds are derived from the plan's content (deterministic).
// Coordinates: the plan's, local (no georeferencing yet).
#include <string>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"

namespace traverse::bim {

struct IfcSettings {
  std::string projectName = "Traverse survey";
  std::string fileName = "model.ifc";  // FILE_NAME in the header
  std::string timestamp = "2000-01-01T00:00:00";  // ISO 8601, FILE_NAME's time stamp
  double slabThickness = 0.2;  // [m] > 0, the floor and ceiling slabs (not measured)
  double leafThickness = 0.05;  // [m] > 0, door leaves and window frames' body
};

// The IFC text; an Invalid error for a plan without a storey or a wall.
Result<std::string> planToIfc(const FloorPlan& plan, const IfcSettings& settings = {});

}  // namespace traverse::bim
