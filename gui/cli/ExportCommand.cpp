// traverse export plan.json [--ifc model.ifc] [--dxf F] [--svg F] [--obj F] [--gltf F] [--glb F]
//                           [--stl F] [--ply F] [--print F.stl] [--scale N] [--min-wall MM]
// traverse check-ifc FILE
#include <chrono>
#include <ctime>
#include <ostream>

#include "bim/IfcCheck.hpp"
#include "bim/PlanExport.hpp"
#include "bim/PlanJson.hpp"
#include "cli/Command.hpp"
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
  bim::PlanExport e;
  e.ifc = ifc;
  e.dxf = dxf;
  e.svg = svg;
  e.meshes = meshes;
  e.print = print;
  if (!numberOption(args, "scale", e.scale, ctx, kName) ||
      !numberOption(args, "min-wall", e.printSettings.minWall, ctx, kName)) {
    return kExitUsage;
  }
  if (!(e.scale > 0)) return fail(ctx, kName, "--scale must be above 0", kExitUsage);
  if (!print.empty() && mesh::meshFormatFromPath(print) != MeshFormat::Stl) {
    return fail(ctx, kName, "--print writes an STL file (.stl)", kExitUsage);
  }
  if (auto st = e.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  if (auto schema = args.value("ifc-schema")) {
    auto parsed = bim::ifcSchemaFromName(*schema);
    if (!parsed) return fail(ctx, kName, "--ifc-schema: " + parsed.error().message, kExitUsage);
    e.ifcSettings.schema = *parsed;
  }
  e.ifcSettings.projectName = args.value("name").value_or(e.ifcSettings.projectName);
  e.ifcSettings.timestamp = nowIso();
  auto plan = bim::readPlanFile(args.positional().front());
  if (!plan) return fail(ctx, kName, plan.error().message);
  auto written = bim::exportPlan(*plan, e, ctx.progress);
  if (!written) return fail(ctx, kName, written.error().message);
  for (const auto& f : *written) ctx.out << f.summary << '\n';
  return kExitOk;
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
      "         [--print F.stl] [--scale N] [--min-wall MM] [--name NAME] [--ifc-schema S]\n\n"
      "The IFC4 model has walls (axis and body, material layer), openings cut through them\n"
      "with their doors and windows, floor and ceiling slabs, columns and spaces with\n"
      "quantities (docs/ifc.md); it is checked as check-ifc does before it is written. The\n"
      "meshes hold one closed solid per element named as in the IFC ('Wall 3'), openings cut\n"
      "(docs/mesh.md).\n\n"
      "  --ifc FILE      the IFC file to write (IFC4 unless --ifc-schema says otherwise)\n"
      "  --ifc-schema S  IFC4 (default) or IFC2X3 for tools that read no IFC4 (older Revit):\n"
      "                  the same model with IfcWallStandardCase walls and an owner history\n"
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
                     "stl", "ply", "print", "scale", "min-wall", "name", "ifc-schema"};
  e.run = runExport;
  Command c;
  c.name = "check-ifc";
  c.summary =
      "check an IFC4 or IFC2X3 file: schema attributes, GlobalIds, contexts, profiles, relations";
  c.help =
      "Usage: traverse check-ifc FILE\n\n"
      "Prints every error and warning; exit 1 when there is an error (docs/ifc.md lists what\n"
      "is checked).\n";
  c.run = runCheckIfc;
  return {e, c};
}

}  // namespace traverse::cli
