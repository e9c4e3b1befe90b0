#pragma once
// The IFC model of a plan written, checked by our check-ifc, and meshed by npm's web-ifc:
// every wall's volume is its box less its openings', its bounding box the plan's within 1 mm.
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "bim/FloorPlan.hpp"
#include "bim/IfcWriter.hpp"

namespace traverse::test {

// A wall's solid as drawn: its box (length x thickness x height) [m3] less its openings'
// (width x height x thickness), and its axis-aligned bounding box on the storey's floor.
double wallVolume(const bim::Wall& w);
Eigen::AlignedBox3d wallBox(const bim::Wall& w, double floor);

// One element as npm's web-ifc meshes it (tests/interop/ifc_meshes.js), in the file's frame.
struct WebIfcMesh {
  long id = 0;  // STEP instance number
  std::size_t triangles = 0;
  double volume = 0;  // signed tetrahedra
  Eigen::Vector3d lo, hi;
};

// web-ifc's meshes by upper-case type ("IFCWALL"), in file order; a missing web-ifc or a
// failed run is a gtest failure and an empty map.
std::map<std::string, std::vector<WebIfcMesh>> webIfcMeshes(const std::string& ifc);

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
