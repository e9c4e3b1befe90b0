// traverse convert IN OUT: between point-cloud formats, streamed.
#include <ostream>

#include "cli/Command.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::cli {
namespace {

int runConvert(const Args& args, Context& ctx) {
  const auto& pos = args.positional();
  if (pos.size() != 2) return fail(ctx, "convert", "give IN and OUT files", kExitUsage);
  CloudWriteOptions options;
  options.binary = !args.has("ascii");
  if (auto v = args.value("las-version")) {
    if (*v == "1.2") {
      options.lasVersionMinor = 2;
    } else if (*v == "1.4") {
      options.lasVersionMinor = 4;
    } else {
      return fail(ctx, "convert", "--las-version must be 1.2 or 1.4", kExitUsage);
    }
  }
  if (auto v = args.value("las-scale")) {
    try {
      options.lasScale = std::stod(*v);
    } catch (const std::exception&) {
      options.lasScale = 0;
    }
    if (!(options.lasScale > 0)) return fail(ctx, "convert", "--las-scale must be > 0", kExitUsage);
  }
  if (cloudFormatFromExtension(pos[1]) == CloudFormat::Unknown) {
    return fail(ctx, "convert",
                "cannot tell the output format from '" + pos[1] +
                    "' (use .ply, .pcd, .las, .xyz or .csv)",
                kExitUsage);
  }
  if (auto st = convertCloudFile(pos[0], pos[1], options, ctx.progress); !st) {
    return fail(ctx, "convert", st.error().message);
  }
  auto info = probeCloudFile(pos[1]);
  if (!info) return fail(ctx, "convert", info.error().message);
  ctx.out << "wrote " << info->pointCount << " points to '" << pos[1] << "' ("
          << info->formatDetail << ")\n";
  return kExitOk;
}

}  // namespace

std::vector<Command> convertCommands() {
  Command convert;
  convert.name = "convert";
  convert.summary = "convert a point cloud between PLY, PCD, LAS and XYZ/CSV";
  convert.help =
      "Usage: traverse convert IN OUT [--ascii] [--las-version 1.2|1.4] [--las-scale M]\n\n"
      "Streams IN into OUT; the output format comes from OUT's extension\n"
      "(.ply .pcd .las .xyz .csv). Fields both formats know are kept.\n"
      "  --ascii            PLY/PCD: write text instead of binary\n"
      "  --las-version V    LAS: 1.2 (point format 3) or 1.4 (point format 7, default)\n"
      "  --las-scale M      LAS: coordinate resolution in metres (default 0.001)\n";
  convert.flags.switches = {"ascii"};
  convert.flags.options = {"las-version", "las-scale"};
  convert.run = runConvert;
  return {convert};
}

}  // namespace traverse::cli
