// traverse floorplan IN --out plan.json [--poses posetree.json] [--threshold M]
//                       [--thickness M] [--ifc F]
#include <filesystem>
#include <ostream>

#include "bim/FloorPlan.hpp"
#include "bim/PlanJson.hpp"
#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "floorplan";

// posetree.json beside a SLAM result's cloud.ply, when the cloud has pose ids.
std::string poseTreeBeside(const std::string& cloudPath) {
  const auto p = std::filesystem::path(cloudPath).parent_path() / "posetree.json";
  return std::filesystem::exists(p) ? p.string() : std::string();
}

void summarise(const bim::FloorPlan& plan, std::ostream& out) {
  std::size_t openings = 0, measured = 0;
  for (const auto& w : plan.walls) {
    openings += w.openings.size();
    measured += !w.thicknessAssumed;
  }
  const auto& st = plan.storeys.front();
  out << "floor plan: storey " << st.floor << " to " << st.ceiling << " m, " << plan.walls.size()
      << " walls (" << measured << " with both faces), " << openings << " openings, "
      << plan.rooms.size() << " rooms, " << plan.columns.size() << " columns\n";
  for (const auto& r : plan.rooms) {
    out << "  " << r.name << ": " << r.area << " m2, perimeter " << r.perimeter << " m\n";
  }
}

int runFloorplan(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud file IN", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out plan.json", kExitUsage);
  bim::FloorPlanSettings s;
  if (!numberOption(args, "threshold", s.planes.threshold, ctx, kName) ||
      !numberOption(args, "thickness", s.defaultThickness, ctx, kName) ||
      !numberOption(args, "floor", s.floor, ctx, kName, false)) {
    return kExitUsage;
  }
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  const auto resolved = cloudPathOf(args.positional().front());  // a cloud or a SLAM folder
  if (!resolved) return fail(ctx, kName, resolved.error().message);
  const std::string in = *resolved;  // the poses beside it are the SLAM run's
  auto cloud = readInputCloud(in, "to make a floor plan of", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  std::string poses = args.value("poses").value_or("");
  if (poses.empty() && cloud->has(kPoseId)) poses = poseTreeBeside(in);
  std::vector<Eigen::Vector3f> viewpoints;
  if (!poses.empty()) {
    auto v = bim::viewpointsOf(*cloud, poses);
    if (!v) return fail(ctx, kName, v.error().message);
    viewpoints = std::move(*v);
  }
  auto plan = bim::extractFloorPlan(*cloud, viewpoints, s, ctx.progress);
  if (!plan) return fail(ctx, kName, in + ": " + plan.error().message);
  for (const auto& w : plan->warnings) ctx.progress.warn(w);
  if (auto st = writeFileAtomically(*out, bim::planToJson(*plan)); !st) {
    return fail(ctx, kName, st.error().message);
  }
  summarise(*plan, ctx.out);
  return kExitOk;
}

}  // namespace

std::vector<Command> floorplanCommands() {
  Command c;
  c.name = kName;
  c.summary = "floor plan of a storey: walls, openings, rooms, columns (plan.json)";
  c.help =
      "Usage: traverse floorplan IN --out plan.json [--poses posetree.json] [--threshold M]\n"
      "                          [--thickness M] [--floor Z]\n\n"
      "IN is a levelled or z-up registered cloud (a SLAM result's cloud.ply: its posetree.json\n"
      "beside it gives each point's viewpoint, which finds open passages and openings onto\n"
      "nothing, such as an outer wall's window with no return behind it). docs/floorplan.md\n"
      "describes the method and plan.json.\n\n"
      "  --out FILE       the plan: storeys, walls (axis, thickness, openings; a low wall with\n"
      "                   its height), rooms, columns\n"
      "  --poses FILE     posetree.json of the cloud's pose ids (default: beside IN)\n"
      "  --threshold M    the plane consensus band [m] (default 0.10)\n"
      "  --thickness M    thickness of a wall seen from one side only [m] (default 0.2)\n"
      "  --floor Z        z of the floor [m] when the cloud does not see it (a pan-tilt\n"
      "                   scanner tilting up from horizontal); default: the floor plane\n";
  c.flags.options = {"out", "poses", "threshold", "thickness", "floor"};
  c.run = runFloorplan;
  return {c};
}

}  // namespace traverse::cli
