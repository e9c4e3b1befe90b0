#include "bim/PlanExport.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "bim/IfcCheck.hpp"
#include "bim/PlanDxf.hpp"
#include "bim/PlanSvg.hpp"
#include "core/AtomicFile.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::bim {
namespace {

Result<std::string> writeIfc(const FloorPlan& plan, const PlanExport& e) {
  IfcSettings s = e.ifcSettings;
  s.fileName = std::filesystem::path(e.ifc).filename().string();
  auto text = planToIfc(plan, s);
  if (!text) return text.error();
  // What we write must pass our own check.
  auto check = checkIfc(*text);
  if (!check) return check.error();
  if (!check->ok()) return Error::invalid("the model fails its check: " + check->errors.front());
  TRAVERSE_TRY(writeFileAtomically(e.ifc, *text));
  const auto count = [&](const char* t) {
    auto it = check->counts.find(t);
    return it == check->counts.end() ? std::size_t{0} : it->second;
  };
  std::ostringstream os;
  os << ifcSchemaName(s.schema) << ": " << count("IFCWALL") + count("IFCWALLSTANDARDCASE")
     << " walls, " << count("IFCOPENINGELEMENT")
     << " openings (" << count("IFCDOOR") << " doors, " << count("IFCWINDOW") << " windows), "
     << count("IFCSPACE") << " spaces, " << count("IFCSLAB") << " slabs, " << count("IFCCOLUMN")
     << " columns";
  return os.str();
}

Result<std::string> writeDxf(const FloorPlan& plan, const std::string& path) {
  DxfSummary n;
  const std::string text = planToDxf(plan, &n);
  TRAVERSE_TRY(writeFileAtomically(path, text));
  std::ostringstream os;
  os << "DXF: " << n.walls << " wall lines, " << n.openings << " opening lines, " << n.rooms
     << " room lines, " << n.texts << " room texts";
  return os.str();
}

Result<std::string> writeSvg(const FloorPlan& plan, const std::string& path, double scale) {
  SvgSummary n;
  auto text = planToSvg(plan, {scale}, &n);
  if (!text) return text.error();
  TRAVERSE_TRY(writeFileAtomically(path, *text));
  std::ostringstream os;
  os << "SVG at 1:" << scale << ": " << n.walls << " walls, " << n.openings << " openings, "
     << n.rooms << " rooms, " << n.dimensions << " dimensions on " << std::fixed
     << std::setprecision(1) << n.width << " x " << n.height << " mm";
  return os.str();
}

Result<std::string> writePrint(const FloorPlan& plan, const PlanExport& e) {
  PrintSettings s = e.printSettings;
  s.scale = e.scale;
  auto print = printMesh(plan, s);
  if (!print) return print.error();
  const auto& c = print->check;
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << "print at 1:" << e.scale << ": "
     << print->mesh.triangles.size() << " triangles, " << print->size.x() << " x "
     << print->size.y() << " x " << print->size.z() << " mm, " << print->thickened
     << " walls thickened to " << s.minWall << " mm; closed " << (c.closed ? "yes" : "no")
     << ", self-intersections " << (c.selfIntersects ? "yes" : "none") << ", bounds a volume "
     << (c.boundsVolume ? "yes" : "no");
  if (!c.ok()) return Error::invalid(os.str() + ": the print is not a watertight solid; not written");
  TRAVERSE_TRY(mesh::writeMeshes(e.print, {print->mesh}));
  return os.str();
}

}  // namespace

Status PlanExport::validate() const {
  if (ifc.empty() && dxf.empty() && svg.empty() && print.empty() && meshes.empty()) {
    return Error::invalid("no file to export: give an IFC, DXF, SVG, mesh or print file");
  }
  if (!(scale > 0)) return Error::invalid("the scale must be above 0");
  for (const auto& m : meshes) {
    if (mesh::meshFormatFromPath(m) == mesh::MeshFormat::Unknown) {
      return Error::invalid(m + ": give a .obj, .gltf, .glb, .stl or .ply file");
    }
  }
  if (!print.empty()) {
    if (mesh::meshFormatFromPath(print) != mesh::MeshFormat::Stl) {
      return Error::invalid(print + ": the 3-D print is written as an STL file (.stl)");
    }
    PrintSettings s = printSettings;
    s.scale = scale;
    TRAVERSE_TRY(s.validate());
  }
  return {};
}

Result<std::vector<ExportedFile>> exportPlan(const FloorPlan& plan, const PlanExport& e,
                                             const Progress& progress) {
  TRAVERSE_TRY(e.validate());
  std::vector<ExportedFile> written;
  // Steps: each file, the meshes (all their files) as one.
  const std::size_t steps = !e.dxf.empty() + !e.svg.empty() + !e.print.empty() + !e.ifc.empty() +
                            (e.meshes.empty() ? 0 : 1);
  std::size_t done = 0;
  const auto stepDone = [&](const char* stage) -> Status {
    progress.report(static_cast<double>(++done) / static_cast<double>(steps), stage);
    return progress.cancelled() ? Status(Error::cancelled()) : Status{};
  };
  const auto step = [&](const std::string& path, const char* stage,
                        const Result<std::string>& summary) -> Status {
    if (!summary) return summary.error();  // writers' errors name the file
    written.push_back({path, *summary});
    return stepDone(stage);
  };
  if (!e.dxf.empty()) TRAVERSE_TRY(step(e.dxf, "DXF plan", writeDxf(plan, e.dxf)));
  if (!e.svg.empty()) TRAVERSE_TRY(step(e.svg, "SVG plan", writeSvg(plan, e.svg, e.scale)));
  if (!e.meshes.empty()) {
    auto meshes = planMeshes(plan);
    if (!meshes) return meshes.error();
    std::size_t triangles = 0;
    for (const auto& m : *meshes) triangles += m.triangles.size();
    for (const auto& path : e.meshes) {
      if (auto st = mesh::writeMeshes(path, *meshes); !st) return st.error();
      std::ostringstream os;
      os << mesh::meshFormatName(mesh::meshFormatFromPath(path)) << ": " << meshes->size()
         << " elements, " << triangles << " triangles";
      written.push_back({path, os.str()});
    }
    TRAVERSE_TRY(stepDone("meshes"));
  }
  if (!e.print.empty()) TRAVERSE_TRY(step(e.print, "3-D print", writePrint(plan, e)));
  if (!e.ifc.empty()) TRAVERSE_TRY(step(e.ifc, "IFC model", writeIfc(plan, e)));
  return written;
}

}  // namespace traverse::bim
