// traverse export plan.json --ifc model.ifc [--name NAME]
// traverse check-ifc FILE
#include <chrono>
#include <ctime>
#include <filesystem>
#include <ostream>

#include "bim/IfcCheck.hpp"
#include "bim/IfcWriter.hpp"
#include "bim/PlanDxf.hpp"
#include "bim/PlanJson.hpp"
#include "cli/Command.hpp"
#include "core/AtomicFile.hpp"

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

int runExport(const Args& args, Context& ctx) {
  constexpr const char* kName = "export";
  if (args.positional().size() != 1) return fail(ctx, kName, "give one plan.json", kExitUsage);
  const auto ifc = args.value("ifc");
  const auto dxf = args.value("dxf");
  if ((!ifc || ifc->empty()) && (!dxf || dxf->empty())) {
    return fail(ctx, kName, "give --ifc model.ifc and/or --dxf plan.dxf", kExitUsage);
  }
  auto plan = bim::readPlanFile(args.positional().front());
  if (!plan) return fail(ctx, kName, plan.error().message);
  if (dxf && !dxf->empty()) {
    bim::DxfSummary n;
    const std::string text = bim::planToDxf(*plan, &n);
    if (auto st = writeFileAtomically(*dxf, text); !st) return fail(ctx, kName, st.error().message);
    ctx.out << "DXF: " << n.walls << " wall lines, " << n.openings << " opening lines, "
            << n.rooms << " room lines, " << n.texts << " room texts\n";
  }
  if (!ifc || ifc->empty()) return kExitOk;
  bim::IfcSettings s;
  s.projectName = args.value("name").value_or(s.projectName);
  s.fileName = std::filesystem::path(*ifc).filename().string();
  s.timestamp = nowIso();
  auto text = bim::planToIfc(*plan, s);
  if (!text) return fail(ctx, kName, args.positional().front() + ": " + text.error().message);
  // What we write must pass our own check.
  auto check = bim::checkIfc(*text);
  if (!check) return fail(ctx, kName, check.error().message);
  if (!check->ok()) return fail(ctx, kName, "the model fails its check: " + check->errors.front());
  if (auto st = writeFileAtomically(*ifc, *text); !st) return fail(ctx, kName, st.error().message);
  const auto count = [&](const char* t) {
    auto it = check->counts.find(t);
    return it == check->counts.end() ? std::size_t{0} : it->second;
  };
  ctx.out << "IFC4: " << count("IFCWALL") << " walls, " << count("IFCOPENINGELEMENT")
          << " openings (" << count("IFCDOOR") << " doors, " << count("IFCWINDOW")
          << " windows), " << count("IFCSPACE") << " spaces, " << count("IFCSLAB") << " slabs, "
          << count("IFCCOLUMN") << " columns\n";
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
  ctx.out << args.positional().front() << ": " << instances << " instances, "
          << r->errors.size() << " errors, " << r->warnings.size() << " warnings\n";
  if (!r->ok()) {
    return fail(ctx, kName, args.positional().front() + " fails the check: " + r->errors.front());
  }
  return kExitOk;
}

}  // namespace

std::vector<Command> exportCommands() {
  Command e;
  e.name = "export";
  e.summary = "IFC4 building model of a floor plan (plan.json)";
  e.help =
      "Usage: traverse export plan.json [--ifc model.ifc] [--dxf plan.dxf] [--name NAME]\n\n"
      "Writes walls (axis and body, material layer), openings cut through them with their\n"
      "doors and windows, floor and ceiling slabs, columns and spaces with quantities\n"
      "(docs/ifc.md). The model is checked as check-ifc does before it is written.\n\n"
      "  --ifc FILE    the IFC4 file to write\n"
      "  --dxf FILE    the 2-D plan as DXF R12 (layers WALLS, OPENINGS, ROOMS, DIMENSIONS,\n"
      "                TEXT; metres)\n"
      "  --name NAME   the project's name (default 'Traverse survey')\n";
  e.flags.options = {"ifc", "dxf", "name"};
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
