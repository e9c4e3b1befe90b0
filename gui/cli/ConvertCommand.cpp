// traverse convert IN OUT: between point-cloud formats, streamed.
#include <ostream>

#include "cli/Command.hpp"
#include "io/FileKind.hpp"
#include "io/cloud/CloudFile.hpp"
#include "sensors/VelodynePcap.hpp"

namespace traverse::cli {
namespace {

// A Velodyne capture becomes one cloud in the sensor frame: every sweep (or the one chosen
// with --sweep), with time counted from the first sweep's start.
Result<PointCloud> pcapCloud(const std::string& path, const Args& args, const Progress& progress) {
  auto capture = sensors::decodeVelodynePcap(path, {}, progress.child(0.0, 0.6));
  if (!capture) return capture.error();
  if (capture->sweeps.empty()) return Error::format("'" + path + "' holds no Velodyne data packets");
  std::size_t first = 0, last = capture->sweeps.size();
  if (auto v = args.value("sweep")) {
    std::size_t index = 0;
    try {
      index = std::stoul(*v);
    } catch (const std::exception&) {
      index = last;
    }
    if (index >= last) {
      return Error::invalid("--sweep must be below " + std::to_string(last) +
                            " (the capture's sweep count)");
    }
    first = index;
    last = index + 1;
  }
  PointCloud cloud;
  const double t0 = capture->sweeps[first].startTime;
  for (std::size_t i = first; i < last; ++i) {
    PointCloud sweep = capture->sweeps[i].cloud;
    const auto shift = static_cast<float>(capture->sweeps[i].startTime - t0);
    for (float& t : sweep.time) t += shift;
    cloud.append(sweep);
  }
  return cloud;
}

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
  if (detectFileKind(pos[0]) == FileKind::Pcap) {
    auto cloud = pcapCloud(pos[0], args, ctx.progress);
    if (!cloud) return fail(ctx, "convert", cloud.error().message);
    if (auto st = writeCloudFile(pos[1], *cloud, options, ctx.progress.child(0.6, 1.0)); !st) {
      return fail(ctx, "convert", st.error().message);
    }
  } else if (auto st = convertCloudFile(pos[0], pos[1], options, ctx.progress); !st) {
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
      "Usage: traverse convert IN OUT [--ascii] [--las-version 1.2|1.4] [--las-scale M]\n"
      "                               [--sweep N]\n\n"
      "Streams IN into OUT; the output format comes from OUT's extension\n"
      "(.ply .pcd .las .xyz .csv). Fields both formats know are kept.\n"
      "IN may also be a Velodyne pcap capture: its packets are decoded into points\n"
      "(x y z intensity ring time, sensor frame, time from the first sweep).\n"
      "  --ascii            PLY/PCD: write text instead of binary\n"
      "  --las-version V    LAS: 1.2 (point format 3) or 1.4 (point format 7, default)\n"
      "  --las-scale M      LAS: coordinate resolution in metres (default 0.001)\n"
      "  --sweep N          pcap: write only sweep N (0-based) instead of all sweeps\n";
  convert.flags.switches = {"ascii"};
  convert.flags.options = {"las-version", "las-scale", "sweep"};
  convert.run = runConvert;
  return {convert};
}

}  // namespace traverse::cli
