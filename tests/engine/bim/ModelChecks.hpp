#pragma once
// The IFC model of a plan written, checked by our check-ifc, and meshed by npm's web-ifc:
// every wall's volume is its box less its openings', its bounding box the plan's within 1 mm.
#include <string>

#include "bim/FloorPlan.hpp"
#include "bim/IfcWriter.hpp"

namespace traverse::test {

// Writes the plan's IFC as <scratch>/<suite>.<test>.ifc/NAME.ifc (the test's own scratch folder,
// a SLAM result, is left alone); returns its path.
std::string writeIfc(const bim::FloorPlan& plan, const std::string& name,
                     bim::IfcSchema schema = bim::IfcSchema::Ifc4);

// writeIfc, then checkIfcFile (no error, no warning, the plan's entity counts) and web-ifc's
// meshes (volumes, bounding boxes, spaces); failures are reported through gtest. IFC2X3's
// walls are IfcWallStandardCase; IFC++ (IFC4 only) counts IFC4 files only.
void checkModel(const bim::FloorPlan& plan, const std::string& name,
                bim::IfcSchema schema = bim::IfcSchema::Ifc4);

}  // namespace traverse::test
