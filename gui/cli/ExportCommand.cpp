// traverse export plan.json [--ifc model.ifc] [--dxf F] [--svg F] [--obj F] [--gltf F] [--glb F]
//                           [--stl F] [--ply F] [--print F.stl] [--scale N] [--min-wall MM]
// traverse check-ifc FILE
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <ostream>

#include "bim/IfcCheck.hpp"
#include "bim/IfcWriter.hpp"
#include "bim/PlanDxf.hpp"
#include "bim/PlanJson.hpp"
#include "bim/PlanModel.hpp"
#include "bim/PlanSvg.hpp"
#include "cli/Command.hpp"
#include "core/AtomicFile.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::cli {
namespace {

std::string nowIso() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string given(const Args& args, const char* flag) {
  return args.value(flag).value_or(std::string());
}

int writeIfc(const Args& args, Context& ctx, const bim::FloorPlan& plan, const std::string& ifc) {
  constexpr const char* kName = "export";
  bim::IfcSettings s;
  s.projectName = args.value("name").value_or(s.projectName);
  s.fileName = std::filesystem::path(ifc).filename().string();
  s.timestamp = nowIso();
  auto text = bim::planToIfc(plan, s);
  if (!text) return fail(ctx, kName, args.positional().front() + ": " + text.error().message);
  // What we write must pass our own check.
  auto check = bim::checkIfc(*text);
  if (!check) return fail(ctx, kName, check.error().message);
  if (!check->ok()) return fail(ctx, kName, "the model fails its check: " + check->errors.front());
  if (auto st = writeFileAtomically(ifc, *text); !st) return fail(ctx, kName, st.error().message);
  const auto count = [&](const char* t) {
    auto it = check->counts.find(t);
    return it == check->counts.end() ? std::size_t{0} : it->second;
  };
  ctx.out << "IFC4: " << count("IFCWALL") << " walls, " << count("IFCOPENINGELEMENT")
          << " openings (" << count("IFCDOOR") << " doors, " << count("IFCWINDOW") << " windows), "
          << count("IFCSPACE") << " spaces, " << count("IFCSLAB") << " slabs, "
          << count("IFCCOLUMN") << " columns\n";
  return kExitOk;
}

int writeSvg(Context& ctx, const bim::FloorPlan& plan, const std::string& svg, double scale) {
  bim::SvgSummary n;
  auto text = bim::planToSvg(plan, {scale}, &n);
  if (!text) return fail(ctx, "export", text.error());
  if (auto st = writeFileAtomically(svg, *text); !st) return fail(ctx, "export", st.error());
  ctx.out << "SVG at 1:" << scale << ": " << n.walls << " walls, " << n.openings << " openings, "
          << n.rooms << " rooms, " << n.dimensions << " dimensions on " << std::fixed
          << std::setprecision(1) << n.width << " x " << n.height << " mm\n"
          << std::defaultfloat;
  return kExitOk;
}

int writeModel(Context& ctx, const bim::FloorPlan& plan, const std::vector<std::string>& paths) {
  auto meshes = bim::planMeshes(plan);
  if (!meshes) return fail(ctx, "export", meshes.error());
  std::size_t triangles = 0;
  for (const auto& m : *meshes) triangles += m.triangles.size();
  for (const auto& path : paths) {
    if (auto st = mesh::writeMeshes(path, *meshes); !st) return fail(ctx, "export", st.error());
    ctx.out << mesh::meshFormatName(mesh::meshFormatFromPath(path)) << ": " << meshes->size()
            << " elements, " << triangles << " triangles\n";
  }
  return kExitOk;
}

int writePrint(const Args& args, Context& ctx, const bim::FloorPlan& plan, const std::string& path,
               double scale) {
  constexpr const char* kName = "export";
  if (mesh::meshFormatFromPath(path) != mesh::MeshFormat::Stl) {
    return fail(ctx, kName, "--print writes an STL file (.stl)", kExitUsage);
  }
  bim::PrintSettings s;
  s.scale = scale;
  if (!numberOption(args, "min-wall", s.minWall, ctx, kName)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  auto print = bim::printMesh(plan, s);
  if (!print) return fail(ctx, kName, print.error());
  const auto& c = print->check;
  ctx.out << std::fixed << std::setprecision(1) << "print at 1:" << scale << ": "
          << print->mesh.triangles.size() << " triangles, " << print->size.x() << " x "
          << print->size.y() << " x " << print->size.z() << " mm, " << print->thickened
          << " walls thickened to " << s.minWall << " mm; closed " << (c.closed ? "yes" : "no")
          << ", self-intersections " << (c.selfIntersects ? "yes" : "none") << ", bounds a volume "
          << (c.boundsVolume ? "yes" : "no") << '\n'
          << std::defaultfloat;
  if (!c.ok()) return fail(ctx, kName, "the print is not a watertight solid; not written");
  if (auto st = mesh::writeMeshes(path, {print->mesh}); !st) return fail(ctx, kName, st.error());
  return kExitOk;
}

int runExport(const Args& args, Context& ctx) {
  constexpr const char* kName = "export";
  if (args.positional().size() != 1) return fail(ctx, kName, "give one plan.json", kExitUsage);
  const std::string ifc = given(args, "ifc"), dxf = given(args, "dxf"), svg = given(args, "svg"),
                    print = given(args, "print");
  std::vector<std::string> meshes;
  using mesh::MeshFormat;
  const std::pair<const char*, MeshFormat> kinds[] = {{"obj", MeshFormat::Obj},
                                                      {"gltf", MeshFormat::Gltf},
                                                      {"glb", MeshFormat::Glb},
                                                      {"stl", MeshFormat::Stl},
                                                      {"ply", MeshFormat::Ply}};
  for (const auto& [flag, format] : kinds) {
    const std::string path = given(args, flag);
    if (path.empty()) continue;
    const MeshFormat f = mesh::meshFormatFromPath(path);
    if (f != format && !(format == MeshFormat::Gltf && f == MeshFormat::Glb)) {
      return fail(ctx, kName, "--" + std::string(flag) + " " + path + ": give a ." + flag + " file",
                  kExitUsage);
    }
    meshes.push_back(path);
  }
  if (ifc.empty() && dxf.empty() && svg.empty() && print.empty() && meshes.empty()) {
    return fail(ctx, kName,
                "give at least one of --ifc, --dxf, --svg, --obj, --gltf, --glb, --stl, --ply "
                "and --print",
                kExitUsage);
  }
  double scale = 100.0;
  if (!numberOption(args, "scale", scale, ctx, kName)) return kExitUsage;
  if (!(scale > 0)) return fail(ctx, kName, "--scale must be above 0", kExitUsage);
  auto plan = bim::readPlanFile(args.positional().front());
  if (!plan) return fail(ctx, kName, plan.error().message);
  if (!dxf.empty()) {
    bim::DxfSummary n;
    const std::string text = bim::planToDxf(*plan, &n);
    if (auto st = writeFileAtomically(dxf, text); !st) return fail(ctx, kName, st.error().message);
    ctx.out << "DXF: " << n.walls << " wall lines, " << n.openings << " opening lines, " << n.rooms
            << " room lines, " << n.texts << " room texts\n";
  }
  if (!svg.empty()) {
    if (const int rc = writeSvg(ctx, *plan, svg, scale); rc != kExitOk) return rc;
  }
  if (!meshes.empty()) {
    if (const int rc = writeModel(ctx, *plan, meshes); rc != kExitOk) return rc;
  }
  if (!print.empty()) {
    if (const int rc = writePrint(args, ctx, *plan, print, scale); rc != kExitOk) return rc;
  }
  return ifc.empty() ? kExitOk : writeIfc(args, ctx, *plan, ifc);
}

int runCheckIfc(const Args& args, Context& ctx) {
  constexpr const char* kName = "check-ifc";
  if (args.positional().size() != 1) return fail(ctx, kName, "give one IFC file", kExitUsage);
  auto r = bim::checkIfcFile(args.positional().front());
  if (!r) return fail(ctx, kName, r.error().message);
  std::size_t instances = 0;
  for (const auto& [type, n] : r->counts) instances += n;
  for (const auto& w : r->warnings) ctx.out << "warning: " << w << '\n';
  for (const auto& e : r->errors) ctx.out << "error: " << e << '\n';
  ctx.out << args.positional().front() << ": " << instances << " instances, " << r->errors.size()
          << " errors, " << r->warnings.size() << " warnings\n";
  if (!r->ok()) {
    return fail(ctx, kName, args.positional().front() + " fails the check: " + r->errors.front());
  }
  return kExitOk;
}

}  // namespace

std::vector<Command> exportCommands() {
  Command e;
  e.name = "export";
  e.summary = "a floor plan (plan.json) as IFC4, DXF, SVG, meshes or a 3-D print";
  e.help =
      "Usage: traverse export plan.json [--ifc model.ifc] [--dxf plan.dxf] [--svg plan.svg]\n"
      "         [--obj F.obj] [--gltf F.gltf|.glb] [--glb F.glb] [--stl F.stl] [--ply F.ply]\n"
      "         [--print F.stl] [--scale N] [--min-wall MM] [--name NAME]\n\n"
      "The IFC4 model has walls (axis and body, material layer), openings cut through them\n"
      "with their doors and windows, floor and ceiling slabs, columns and spaces with\n"
      "quantities (docs/ifc.md); it is checked as check-ifc does before it is written. The\n"
      "meshes hold one closed solid per element named as in the IFC ('Wall 3'), openings cut\n"
      "(docs/mesh.md).\n\n"
      "  --ifc FILE      the IFC4 file to write\n"
      "  --dxf FILE      the 2-D plan as DXF R12 (layers WALLS, OPENINGS, ROOMS, DIMENSIONS,\n"
      "                  TEXT; metres)\n"
      "  --svg FILE      the 2-D plan as SVG at 1:scale (groups walls, openings, rooms,\n"
      "                  dimensions; 1 unit = 1 mm of paper)\n"
      "  --obj, --gltf, --glb, --stl, --ply FILE\n"
      "                  the building model as meshes (metres, the plan's frame; STL and PLY\n"
      "                  hold all elements in one mesh)\n"
      "  --print FILE    a watertight STL to 3-D print: millimetres at 1:scale, no ceilings,\n"
      "                  walls at least --min-wall thick; checked (closed, no\n"
      "                  self-intersection, bounds a volume) and not written if it fails\n"
      "  --scale N       1:N for --svg and --print (default 100)\n"
      "  --min-wall MM   the printer's thinnest wall (default 1 mm)\n"
      "  --name NAME     the project's name (default 'Traverse survey')\n";
  e.flags.options = {"ifc", "dxf", "svg",   "obj",   "gltf",     "glb",
                     "stl", "ply", "print", "scale", "min-wall", "name"};
  e.run = runExport;
  Command c;
  c.name = "check-ifc";
  c.summary = "check an IFC4 file: schema attributes, GlobalIds, contexts, profiles, relations";
  c.help =
      "Usage: traverse check-ifc FILE\n\n"
      "Prints every error and warning; exit 1 when there is an error (docs/ifc.md lists what\n"
      "is checked).\n";
  c.run = runCheckIfc;
  return {e, c};
}

}  // namespace traverse::cli
