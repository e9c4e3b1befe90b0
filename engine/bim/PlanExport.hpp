#pragma once
// A floor plan written to the files a BIM modeller asks for, in one call: the IFC4 model
// (checked by checkIfc before it is written), the DXF and SVG plans, the building model as
// meshes (OBJ, glTF/GLB, STL, PLY) and a watertight 3-D print STL. `traverse export` and the
// window's File > Export Model… both write through it.
//
//   bim::PlanExport e;
//   e.ifc = "model.ifc";
//   e.svg = "plan.svg";
//   auto written = bim::exportPlan(plan, e, progress);  // per file, what it holds
//
// Files are written atomically in the order DXF, SVG, meshes, print, IFC. The first failure
// stops the export with a one-sentence error; the files written before it stay. Progress is
// reported per file, and a cancel is honoured between files.
#include <string>
#include <vector>

#include "bim/FloorPlan.hpp"
#include "bim/IfcWriter.hpp"
#include "bim/PlanModel.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::bim {

struct PlanExport {
  std::string ifc, dxf, svg;        // empty: not written
  std::vector<std::string> meshes;  // .obj, .gltf, .glb, .stl or .ply, one file each
  std::string print;                // a .stl, or empty
  double scale = 100.0;             // 1:scale for the SVG and the print, > 0
  PrintSettings printSettings;      // its scale is `scale`
  IfcSettings ifcSettings;          // its fileName is the IFC path's file name
  // An Invalid error naming the problem: no file asked for, a scale <= 0, a mesh path of an
  // unknown kind, a print that is no .stl, bad print settings.
  Status validate() const;
};

struct ExportedFile {
  std::string path;
  std::string summary;  // one line, e.g. "IFC4: 9 walls, 4 openings (2 doors, 2 windows), ..."
};

Result<std::vector<ExportedFile>> exportPlan(const FloorPlan& plan, const PlanExport& request,
                                             const Progress& progress = Progress::none());

}  // namespace traverse::bim
