// traverse info FILE...: a summary of each bag, rosbag2 folder, pcap capture or cloud file.
#include <ostream>

#include "cli/Command.hpp"
#include "io/FileKind.hpp"
#include "io/bag/BagInfoFormat.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/recording/RecordingInfoFormat.hpp"
#include "io/rosbag2/Rosbag2Info.hpp"
#include "octree/EptReader.hpp"
#include "sensors/PcapInfo.hpp"

namespace traverse::cli {
namespace {

Result<std::string> describe(const std::string& path, const Progress& progress) {
  switch (detectFileKind(path)) {
    case FileKind::Missing: return Error::io("no such file '" + path + "'");
    case FileKind::RosBag1: return describeBag(path, progress);
    case FileKind::RosBag2:
      return isMcapBagFolder(path) ? describeMcap(path, progress) : describeRosbag2(path);
    case FileKind::Mcap: return describeMcap(path, progress);
    case FileKind::Pcap: return describePcap(path);
    case FileKind::PointCloud: return describeCloudFile(path);
    case FileKind::Ept: return octree::describeEpt(path);
    case FileKind::Unknown: break;
  }
  return Error::unsupported("'" + path +
                            "' is not a bag, pcap or point-cloud file (or EPT folder) Traverse can read");
}

int runInfo(const Args& args, Context& ctx) {
  if (args.positional().empty()) return fail(ctx, "info", "give at least one FILE", kExitUsage);
  int code = kExitOk;
  bool first = true;
  for (const auto& path : args.positional()) {
    auto text = describe(path, ctx.progress);
    if (!text) {
      code = fail(ctx, "info", text.error().message);
      continue;
    }
    if (!first) ctx.out << '\n';
    ctx.out << *text;
    if (!text->empty() && text->back() != '\n') ctx.out << '\n';
    first = false;
  }
  return code;
}

}  // namespace

std::vector<Command> infoCommands() {
  Command info;
  info.name = "info";
  info.summary = "summary of a bag, rosbag2 folder, MCAP, pcap, point-cloud file or EPT";
  info.help =
      "Usage: traverse info FILE...\n\n"
      "Prints a summary of each FILE:\n"
      "  ROS bag v2.0    the layout of 'rosbag info' (duration, start, end, size, messages,\n"
      "                  compression, types with md5, topics with message counts)\n"
      "  rosbag2 folder  the layout of 'ros2 bag info' (sqlite3 or mcap storage)\n"
      "  MCAP file       the same, plus profile, writer, chunks and their compression, and\n"
      "                  whether the summary was used or a cut file was scanned\n"
      "  pcap            Velodyne data and position packets, product, return mode, duration\n"
      "  point cloud     format, point count, fields, bounds (PLY, PCD, LAS, XYZ/CSV)\n"
      "  EPT folder      Entwine Point Tile octree (traverse index): points, bounds, cube,\n"
      "                  nodes, depth, span, schema, points per depth, warnings\n"
      "The kind is read from the file's first bytes, not its name.\n";
  info.run = runInfo;
  return {info};
}

}  // namespace traverse::cli
