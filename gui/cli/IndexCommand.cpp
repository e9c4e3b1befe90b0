// traverse index IN... --out DIR: an Entwine Point Tile octree of one or more clouds.
#include <iomanip>
#include <ostream>

#include "cli/Command.hpp"
#include "octree/EptBuilder.hpp"

namespace traverse::cli {
namespace {

int runIndex(const Args& args, Context& ctx) {
  if (args.positional().empty()) return fail(ctx, "index", "give at least one input cloud", kExitUsage);
  const auto out = args.value("out");
  if (!out) return fail(ctx, "index", "give --out DIR (a new or empty folder)", kExitUsage);
  octree::IndexSettings settings;
  double memory = double(settings.memoryMb), span = settings.span, scale = settings.scale;
  double threads = settings.workers;
  if (!numberOption(args, "memory", memory, ctx, "index") ||
      !numberOption(args, "span", span, ctx, "index") ||
      !numberOption(args, "scale", scale, ctx, "index") ||
      !numberOption(args, "threads", threads, ctx, "index")) {
    return kExitUsage;
  }
  settings.memoryMb = static_cast<std::size_t>(memory);
  settings.span = static_cast<int>(span);
  settings.scale = scale;
  settings.workers = static_cast<int>(threads);
  if (auto st = settings.validate(); !st) return fail(ctx, "index", st.error().message, kExitUsage);
  auto report = octree::buildEpt(args.positional(), *out, settings, ctx.progress);
  if (!report) return fail(ctx, "index", report.error());
  ctx.out << "indexed " << report->points << " points into '" << *out << "': " << report->nodes
          << " nodes, depth 0-" << report->depth << ", span " << settings.span << ", resolution "
          << report->scale << " m\n"
          << std::fixed << std::setprecision(1) << "time " << report->seconds
          << " s; largest bucket " << report->largestBucket << " points";
  if (report->bucketsSplit) ctx.out << " (" << report->bucketsSplit << " buckets split again)";
  ctx.out << "\n";
  return kExitOk;
}

}  // namespace

std::vector<Command> indexCommands() {
  Command index;
  index.name = "index";
  index.summary = "build an Entwine Point Tile (EPT) octree of large clouds";
  index.help =
      "Usage: traverse index IN... --out DIR [--memory MB] [--span N] [--scale M] [--threads N]\n\n"
      "Streams the clouds IN (PLY, PCD, LAS, XYZ/CSV, or a SLAM result folder's cloud.ply)\n"
      "into an Entwine Point Tile 1.0.0 octree in DIR: ept.json, ept-hierarchy/*.json and\n"
      "binary tiles ept-data/D-X-Y-Z.bin (X Y Z int32 scaled, Intensity, and Classification,\n"
      "GpsTime, Red Green Blue when the input has them). Memory stays within the budget\n"
      "whatever the size of the input. PDAL, QGIS and Potree read the result;\n"
      "'traverse info DIR' describes it.\n"
      "  --out DIR      a new or empty folder\n"
      "  --memory MB    peak memory budget in MB (default 2048, at least 256)\n"
      "  --span N       grid cells along a node's edge, a power of 2 (default 128)\n"
      "  --scale M      coordinate resolution in metres (default 0.0001)\n"
      "  --threads N    threads building subtrees (default 2)\n";
  index.flags.options = {"out", "memory", "span", "scale", "threads"};
  index.run = runIndex;
  return {index};
}

}  // namespace traverse::cli
