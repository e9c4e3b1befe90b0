// traverse planes IN --out planes.json [--threshold M] [--min-area M2] [--blurred]
//                 [--cloud OUT.ply]
#include <ostream>

#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"
#include "segment/Planes.hpp"
#include "segment/PlanesJson.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "planes";

void summarise(const segment::PlaneResult& r, std::size_t points, std::ostream& out) {
  std::size_t count[5] = {};
  for (const auto& p : r.planes) ++count[static_cast<int>(p.planeClass)];
  out << "planes: " << r.planes.size() << " (" << count[0] << " floor, " << count[1] << " ceiling, "
      << count[2] << " wall, " << count[3] << " pillar, " << count[4] << " other), " << r.assigned
      << " of " << points << " points on a plane\n";
}

int runPlanes(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud file IN", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out planes.json", kExitUsage);
  segment::PlaneSettings s;
  if (!numberOption(args, "threshold", s.threshold, ctx, kName) ||
      !numberOption(args, "min-area", s.minArea, ctx, kName)) {
    return kExitUsage;
  }
  s.blurredSeeds = args.has("blurred");
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  auto cloud = readInputCloud(args.positional().front(), "to find planes in", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  auto r = segment::extractPlanes(cloud->positions, s, ctx.progress);
  if (!r) return fail(ctx, kName, r.error().message);
  if (auto st = writeFileAtomically(*out, segment::planesJson(*r, cloud->origin, cloud->size(), s));
      !st) {
    return fail(ctx, kName, st.error().message);
  }
  if (const auto cloudOut = args.value("cloud")) {
    PointCloud labelled = std::move(*cloud);
    labelled.setFields(labelled.fields() | kPlaneId);
    labelled.planeId = r->planeId;
    if (auto st = writeCloudFile(*cloudOut, labelled, {}, ctx.progress); !st) {
      return fail(ctx, kName, st.error().message);
    }
  }
  summarise(*r, r->planeId.size(), ctx.out);
  return kExitOk;
}

}  // namespace

std::vector<Command> planesCommands() {
  Command c;
  c.name = kName;
  c.summary = "extract planes with classes (floor, ceiling, wall, pillar, other)";
  c.help =
      "Usage: traverse planes IN --out planes.json [--threshold M] [--min-area M2]\n"
      "                       [--blurred] [--cloud OUT.ply]\n\n"
      "  --out FILE       the planes: id, class, unit normal and offset d (normal . x = d),\n"
      "                   inliers, rms [m], area [m2] and outline (hull, 3-D points)\n"
      "  --threshold M    the consensus band [m] (default 0.10, seed 001's 10 cm)\n"
      "  --min-area M2    smaller pieces are no plane [m2] (default 0.5)\n"
      "  --blurred        also planes whose points are rougher than the cloud's median\n"
      "                   noise but spread like noise, after the smooth ones (a wall seen\n"
      "                   only from far, such as a corridor's end; the floor plan's default)\n"
      "  --cloud OUT      IN with each point's plane (plane_id, -1 for none)\n";
  c.flags.options = {"out", "threshold", "min-area", "cloud"};
  c.flags.switches = {"blurred"};
  c.run = runPlanes;
  return {c};
}

}  // namespace traverse::cli
