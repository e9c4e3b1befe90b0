#pragma once
// IFC design models read through IFC++ (Debian's libifcplusplus-dev: its STEP reader and its
// carve-based geometry converter, which subtracts openings from the elements they void).
// IFC++ and carve stay in IfcModel.cpp.
//
// One mesh per building element (IfcElement) with a body: walls with their openings cut,
// slabs, roofs, columns, doors, windows, stairs, members, furniture... Left out: spaces and
// the site, building and storey (spatial elements, not elements: a space is air, a site's
// terrain is no part of the building), openings and other feature elements (they are
// subtracted, not built) and virtual elements. A door or window built from parts (frames,
// mullions, a glass plate aggregated under it, as IfcOpenShell writes them) is one mesh with
// all its parts.
//
// Names, for the name-based labelling of sim::modelSurface and asbuilt: the element's Name
// when it holds its kind's word ("Wall 3", "South wall"; a slab's also "floor", "roof" or
// "ceiling": "Floor of Lab", "South roof"), the Name with the kind appended
// otherwise ("D01 (Door)"), or the kind numbered in file order when it has no Name or only
// the kind ("Door 1", "Window 2"); a name shared by several elements gets their number in
// file order. The kind is the IFC class without "Ifc" and "StandardCase", in words
// ("IfcWallStandardCase": "Wall", "IfcStairFlight": "Stair flight", furnishing: "Furniture").
//
// Units and frame: IFC++ applies the file's length unit (a millimetre file comes out in
// metres) and every placement: vertices are world coordinates in metres, times `scale`.
// Triangles are as the converter's faces wind them (outward for its closed solids); an
// element whose solids are closed and enclose a negative volume is turned outward.
//
// Threads: IFC++ needs a UTF-8 character type (LC_CTYPE), which is process-wide; it is set for
// the read and restored after, and reads on several threads take turns (one holds it at a
// time). Other code reading LC_CTYPE during a read sees UTF-8. Cost: the file's entities, plus one CSG subtraction per
// opening (IfcOpenHouse, 2,900 lines: well under a second).
#include <cstddef>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"

namespace traverse::mesh {

struct IfcElementMesh {
  TriangleMesh mesh;         // named as above, metres
  std::string type;          // the IFC class, "IfcWallStandardCase"
  std::string globalId;      // its GlobalId
  int entityId = 0;          // its STEP instance number (#id)
  bool closed = false;       // every solid the converter gave is closed (mesh::checkEdges)
  std::size_t openings = 0;  // IfcOpeningElements voiding it
};

struct IfcModel {
  std::vector<IfcElementMesh> elements;  // file order
  std::vector<std::string> warnings;     // one sentence each (IFC++'s messages, open solids)
  double metresPerUnit = 1.0;            // the file's length unit
  std::size_t products = 0;              // IfcElements in the file (with and without a body)
};

// The elements of an IFC file. Errors, one sentence each: Io when the file cannot be read,
// Format for a file that is no IFC (no STEP header), a truncated one (no END-ISO-10303-21),
// one with an instance number given twice (IFC++'s converter would crash on it) or one IFC++
// cannot parse, Invalid for an IFC without any element geometry or a scale
// that is not > 0.
Result<IfcModel> readIfc(const std::string& path, double scale = 1.0);

// readIfc's meshes (for mesh::readModel).
Result<std::vector<TriangleMesh>> readIfcModel(const std::string& path, double scale = 1.0);

}  // namespace traverse::mesh
