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
//
// IFC2X3 (for older Revit and other tools that read no IFC4), the same model in the 2X3
// schema: every rooted entity has an IfcOwnerHistory (required there; one per file, its
// creation date the settings' timestamp), walls are IfcWallStandardCase (the 2X3 entity for
// a wall with an axis and a material layer set usage), openings, columns, doors and windows
// without IFC4's predefined and operation types, IFC2X3's material layer attributes, spaces
// INTERNAL, and the spaces' quantities named 'BaseQuantities'. FILE_SCHEMA 'IFC2X3',
// view definition CoordinationView_V2.0.
#include <string>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"

namespace traverse::bim {

enum class IfcSchema { Ifc4, Ifc2x3 };
const char* ifcSchemaName(IfcSchema s);  // "IFC4", "IFC2X3" (FILE_SCHEMA's spelling)
// "IFC4" or "IFC2X3" (any case); an Invalid error naming both otherwise.
Result<IfcSchema> ifcSchemaFromName(const std::string& name);

struct IfcSettings {
  IfcSchema schema = IfcSchema::Ifc4;
  std::string projectName = "Traverse survey";
  std::string fileName = "model.ifc";  // FILE_NAME in the header
  std::string timestamp = "2000-01-01T00:00:00";  // ISO 8601, FILE_NAME's time stamp
  double slabThickness = 0.2;  // [m] > 0, the floor and ceiling slabs (not measured)
  double leafThickness = 0.05;  // [m] > 0, door leaves and window frames' body
};

// The IFC text; an Invalid error for a plan without a storey or a wall.
Result<std::string> planToIfc(const FloorPlan& plan, const IfcSettings& settings = {});

}  // namespace traverse::bim
