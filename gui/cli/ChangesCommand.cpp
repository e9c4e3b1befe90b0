// traverse changes A B --out DIR [--voxel M] [--min-volume M3] [--noise M]
#include <filesystem>
#include <iomanip>
#include <ostream>

#include "changes/Changes.hpp"
#include "cli/Command.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "changes";

void summarise(const changes::ChangeResult& r, std::ostream& out) {
  std::size_t count[4] = {};
  for (const auto& c : r.changes) ++count[static_cast<int>(c.changeClass)];
  out << "registration: rmse " << std::fixed << std::setprecision(4) << r.registration.rmse
      << " m, fitness " << std::setprecision(3) << r.registration.fitness << "; level of detection "
      << std::setprecision(3) << r.levelOfDetection << " m\n";
  out << "changes: " << r.changes.size() << " (" << count[0] << " added, " << count[1] << " removed, "
      << count[2] << " moved, " << count[3] << " unobserved)\n";
  for (const auto& c : r.changes) {
    out << "  " << std::left << std::setw(10) << changes::changeClassName(c.changeClass) << std::right
        << std::setprecision(2) << " box [" << c.min.x() << ", " << c.min.y() << ", " << c.min.z()
        << "] .. [" << c.max.x() << ", " << c.max.y() << ", " << c.max.z() << "] m, "
        << std::setprecision(3) << c.volume << " m3, " << c.points << " points\n";
  }
}

int runChanges(const Args& args, Context& ctx) {
  if (args.positional().size() != 2) {
    return fail(ctx, kName, "give two epochs A and B (SLAM result folders)", kExitUsage);
  }
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out DIR", kExitUsage);
  changes::ChangeSettings s;
  if (!numberOption(args, "voxel", s.voxel, ctx, kName) ||
      !numberOption(args, "min-volume", s.minVolume, ctx, kName) ||
      !numberOption(args, "noise", s.noise, ctx, kName)) {
    return kExitUsage;
  }
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  auto a = changes::loadEpoch(args.positional()[0], ctx.progress.child(0.0, 0.15));
  if (!a) return fail(ctx, kName, a.error().message);
  auto b = changes::loadEpoch(args.positional()[1], ctx.progress.child(0.15, 0.3));
  if (!b) return fail(ctx, kName, b.error().message);
  auto r = changes::detectChanges(*a, *b, s, Eigen::Isometry3d::Identity(),
                                  ctx.progress.child(0.3, 0.9));
  if (!r) return fail(ctx, kName, r.error().message);
  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (ec) return fail(ctx, kName, *out + ": cannot be created (" + ec.message() + ")");
  const std::string json = *out + "/changes.json", ply = *out + "/changes.ply";
  if (auto st = writeFileAtomically(json, changes::changesJson(*r, s)); !st) {
    return fail(ctx, kName, st.error().message);
  }
  if (auto st = writeCloudFile(ply, changes::changesCloud(*a, *b, *r), {}, ctx.progress.child(0.9, 1.0));
      !st) {
    return fail(ctx, kName, st.error().message);
  }
  summarise(*r, ctx.out);
  ctx.out << "wrote " << json << "\nwrote " << ply << "\n";
  return kExitOk;
}

}  // namespace

std::vector<Command> changesCommands() {
  Command c;
  c.name = kName;
  c.summary = "changes between two survey epochs (added, removed, moved, unobserved)";
  c.help =
      "Usage: traverse changes A B --out DIR [--voxel M] [--min-volume M3] [--noise M]\n\n"
      "A and B are SLAM results of the same place (`traverse slam --out` folders: cloud.ply\n"
      "with pose ids, posetree.json, trajectory.tum), or cloud files with a pose_id field and\n"
      "posetree.json beside them. B is registered to A (point-to-plane ICP, robust kernel; both\n"
      "runs must start near the same pose), both are voxelised, and a cell occupied in one epoch\n"
      "and crossed by the other epoch's rays (free space it saw) is a change; occupied in B but\n"
      "never seen by A is unobserved, never added. Changed cells are clustered; a removed and an\n"
      "added cluster of the same shape nearby are one moved change.\n"
      "  --out DIR        writes DIR/changes.json (class, box min/max, points, volume per change,\n"
      "                   registration rmse and T_a_b; A's frame) and DIR/changes.ply (A grey,\n"
      "                   removed red, added green, moved blue, unobserved yellow)\n"
      "  --voxel M        grid cell [m] (default 0.05)\n"
      "  --min-volume M3  smaller changes are dropped [m3] (default 0.03; volume = the box of the\n"
      "                   change's points, each side at least one voxel)\n"
      "  --noise M        the clouds' noise [m] (default 0.03); level of detection = registration\n"
      "                   rmse + noise\n";
  c.flags.options = {"out", "voxel", "min-volume", "noise"};
  c.run = runChanges;
  return {c};
}

}  // namespace traverse::cli
