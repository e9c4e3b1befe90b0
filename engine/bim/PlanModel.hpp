#pragma once
// The floor plan as triangle meshes (issue 14 item 5): the building model a mesh viewer or
// a game engine shows, and its 3-D print (seed 003 Fig 20).
//
// planMeshes: one closed solid per element, named like the IFC's (bim/IfcWriter.hpp):
//   "Wall 1".."Wall n"   the wall's box (axis from start to end, thickness across it, floor
//                        to its height) with every opening cut through: the faces are split
//                        into rectangles around the openings and the reveals (jambs, sills,
//                        heads) close the holes, so each edge is shared by two triangles and
//                        the volume is length x height x thickness less the openings'
//                        width x height x thickness (openings clipped to the wall)
//   "Floor of R", "Ceiling of R"  per room its polygon extruded down from the floor and up
//                        from the ceiling by `slabThickness` (as the IFC's slabs)
//   "Column 1"..         the column's section from the floor to its height
// In the plan's frame (metres, z up, the storey's floor at its z).
//
// printMesh: the model for a printer, in millimetres at 1:scale with its lowest corner at
// the origin: walls thickened to at least `minWall` (about their axis), standing on the
// room floors (walls reach down through the slab), columns; no ceilings, so the rooms are
// seen from above. The parts overlap and touch, so they are made one watertight surface by
// alpha wrapping (mesh/Watertight.hpp) and checked (closed, no self-intersection, bounds a
// volume). The wrap lies outside the parts, within `offset`: the print's bounding box is the
// model's grown by at most offset each side.
//
// Deterministic, single-threaded. planMeshes is linear in the plan (quadratic in a wall's
// openings); printMesh's cost is the wrap's (docs/mesh.md).
#include <vector>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"
#include "mesh/Watertight.hpp"

namespace traverse::bim {

struct ModelSettings {
  double slabThickness = 0.2;  // [m] > 0, the floor and ceiling slabs (as IfcSettings)
};

// Walls, then per room its floor and ceiling, then columns; an Invalid error for a plan
// without a storey or a wall, or a bad slab thickness.
Result<std::vector<mesh::TriangleMesh>> planMeshes(const FloorPlan& plan,
                                                   const ModelSettings& settings = {});

// One wall's solid with its openings cut (the plan's frame, standing on `floorZ`), built
// with `thickness` (the wall's own, or a print's minimum) from `bottom` below the floor.
mesh::TriangleMesh wallSolid(const Wall& wall, double floorZ, double thickness,
                             double bottom = 0.0);

struct PrintSettings {
  double scale = 100.0;        // 1:scale, > 0
  double minWall = 1.0;        // [mm] > 0, the printer's thinnest wall (walls and the floor)
  double slabThickness = 0.2;  // [m] > 0, the floor under the rooms (at least minWall printed)
  mesh::WrapSettings wrap;     // [mm] alpha 1 mm, offset 0.1 mm
  Status validate() const;
};

struct PrintResult {
  mesh::TriangleMesh mesh;                              // [mm] lowest corner at the origin
  mesh::SolidCheck check;                               // of `mesh`
  Eigen::Vector3d size = Eigen::Vector3d::Zero();       // [mm] the print's bounding box
  Eigen::Vector3d modelSize = Eigen::Vector3d::Zero();  // [mm] the parts' before wrapping
  std::size_t thickened = 0;  // walls drawn thicker than the plan's to reach minWall
};

// The print; an Invalid error for bad settings or a plan without a storey or a wall.
Result<PrintResult> printMesh(const FloorPlan& plan, const PrintSettings& settings = {});

}  // namespace traverse::bim
