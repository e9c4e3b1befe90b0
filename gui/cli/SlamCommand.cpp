// traverse slam BAG --out DIR: the SLAM Post-process (seed 000 section 2.1).
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "cli/Command.hpp"
#include "slam/Slam.hpp"

namespace traverse::cli {
namespace {

// --config FILE first (a saved report.json "parameters" object or a bare config), then flags.
bool buildConfig(const Args& args, slam::SlamConfig& c, Context& ctx) {
  if (const auto file = args.value("config")) {
    std::ifstream in(*file);
    if (!in) {
      fail(ctx, "slam", *file + ": cannot be read", kExitUsage);
      return false;
    }
    std::stringstream text;
    text << in.rdbuf();
    auto parsed = slam::slamConfigFromJson(text.str());
    if (!parsed) {
      fail(ctx, "slam", *file + ": " + parsed.error().message, kExitUsage);
      return false;
    }
    c = *parsed;
  }
  c.bagPath = args.positional().front();
  if (auto v = args.value("name")) c.processName = *v;
  if (auto v = args.value("profile")) c.profile = *v;
  if (auto v = args.value("rig")) c.rigPath = *v;
  if (auto v = args.value("topic")) c.topic = *v;
  if (auto v = args.value("imu-topic")) c.imuTopic = *v;
  if (args.has("no-imu")) c.useImu = false;
  if (args.has("skip-first")) c.skipFirstInterval = true;
  if (args.has("loss-detection")) c.lossDetection = true;
  if (args.has("keep-reflections")) c.removeReflections = false;
  if (!numberOption(args, "fixed-interval", c.fixedInterval, ctx, "slam")) return false;
  if (args.has("interval")) c.intervals.clear();
  for (const auto& text : args.values("interval")) {
    auto i = slam::parseInterval(text);
    if (!i) {
      fail(ctx, "slam", i.error().message, kExitUsage);
      return false;
    }
    c.intervals.push_back(*i);
  }
  if (auto st = c.validate(); !st) {
    fail(ctx, "slam", st.error().message, kExitUsage);
    return false;
  }
  return true;
}

void printReport(const slam::SlamResult& r, Context& ctx) {
  const auto& rep = r.report;
  ctx.out << std::fixed << std::setprecision(1) << "SLAM on " << rep.topic
          << (rep.recordingKind.empty() ? "" : " (" + rep.recordingKind + ")") << ": "
          << rep.sweepsProcessed << " sweeps (" << rep.processedDuration << " s) in "
          << rep.totalSeconds << " s, " << rep.sweepsPerSecond << " sweeps/s, "
          << std::setprecision(2) << rep.realTimeFactor << "x real time\n";
  ctx.out << std::setprecision(2) << "  trajectory  " << r.trajectory.size() << " poses, "
          << r.trajectory.pathLength() << " m, " << r.keyframes.size() << " keyframes\n";
  ctx.out << std::setprecision(4) << "  residuals   mean " << rep.meanRmse << " m, max "
          << rep.maxRmse << " m, fitness " << rep.meanFitness << '\n';
  ctx.out << "  cloud       " << rep.cloudPoints << " points\n";
  if (rep.reflectionPoints > 0 || rep.movingPoints > 0 || !rep.glass.empty()) {
    ctx.out << "  ghosts      " << rep.reflectionPoints << " reflection points behind "
            << rep.glass.size() << " glass panes, " << rep.movingPoints
            << " points of people walking through: moved out of cloud.ply\n";
  }
  ctx.out << std::setprecision(2) << "  losses      " << rep.losses.size()
          << (rep.lostTrack ? " (the run LOST TRACK)" : "") << '\n';
  for (const auto& l : rep.losses) {
    ctx.out << "    " << l.time << " s ";
    if (l.duration > 0) ctx.out << "(for " << l.duration << " s) ";
    ctx.out << l.step << ": " << l.reason << " — "
            << (l.recovered ? "recovered" : "not recovered") << '\n';
  }
  for (const auto& f : rep.files) ctx.out << "  wrote       " << f << '\n';
}

int runSlamCommand(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, "slam", "give one BAG", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, "slam", "give --out DIR", kExitUsage);
  slam::SlamConfig config;
  if (!buildConfig(args, config, ctx)) return kExitUsage;
  auto result = slam::runSlam(config, *out, ctx.progress);
  if (!result) return fail(ctx, "slam", result.error());
  printReport(*result, ctx);
  return kExitOk;
}

}  // namespace

std::vector<Command> slamCommands() {
  Command c;
  c.name = "slam";
  c.summary = "SLAM Post-process: trajectory, point cloud and pose tree of a recording";
  c.help =
      "Usage: traverse slam RECORDING --out DIR [--interval FROM:TO]... [--skip-first]\n"
      "       [--fixed-interval S] [--loss-detection] [--profile P] [--rig FILE]\n"
      "       [--keep-reflections]\n"
      "       [--topic T] [--imu-topic T | --no-imu] [--name NAME] [--config FILE]\n\n"
      "Two-step SLAM of a backpack recording (seed 000): step 1 registers per-ring\n"
      "features sweep to local map with motion correction, step 2 refines with all points\n"
      "by point-to-plane ICP in 5 s windows; the bag's IMU (if any) predicts and\n"
      "de-skews rotations. Sweeps come from sensor_msgs/PointCloud2 or raw\n"
      "velodyne_msgs/VelodyneScan packets. RECORDING (backpack-vlp16) is a ROS 1 bag, a ROS 2\n"
      "bag folder (metadata.yaml with .db3 or .mcap files), a .db3 or .mcap file, or a\n"
      "VeloView pcap capture (its VLP-16 packets cut into sweeps where the azimuth wraps; a\n"
      "pcap has no IMU, so the LiDAR alone tracks; the report says so). Camera images are\n"
      "read from ROS 1 bags only. The map frame is levelled: z up, z = 0 on the\n"
      "floor under the start. Writes into DIR:\n"
      "  trajectory.tum     sensor poses in the map frame, stamped with the sweeps' header\n"
      "                     times (TUM: t x y z qx qy qz qw)\n"
      "  trajectory_coarse.tum  step 1's poses, same frame\n"
      "  cloud.ply          binary PLY, map frame, deskewed, 2 cm voxels, pose id per point\n"
      "  reflections.ply    backpack-vlp16: the reflection ghosts moved out of cloud.ply\n"
      "                     (mirror images of surfaces seen directly, behind glass); the\n"
      "                     panes and the count are in report.json\n"
      "  posetree.json      keyframes with pose, time, their point range in cloud.ply and\n"
      "                     the least-blurred front/back image (files in images/)\n"
      "  report.json        timing, sweeps/s, losses, residuals and every parameter;\n"
      "                     rover-2d: the extrinsics used and where they came from\n"
      "  floorplan.ply      rover-2d only: the horizontal scanner's 2-D floor plan\n"
      "  --interval FROM:TO process this part (seconds from the recording start); repeat\n"
      "                     for several, in time order (default: the whole recording)\n"
      "  --skip-first       skip the first interval\n"
      "  --fixed-interval S split the selection into intervals of S seconds\n"
      "  --loss-detection   detect implausible motion, gaps and degenerate matches,\n"
      "                     re-register (filtered: passthrough, SOR, MLS) and go on;\n"
      "                     backpack-vlp16 and rover-2d\n"
      "  --profile P        rig profile: backpack-vlp16 (default), rover-2d (horizontal +\n"
      "                     vertical LaserScan and odometry), static-pantilt (stations)\n"
      "  --rig FILE         rover-2d: a Traverse rig file (docs/rig.md) with the\n"
      "                     scanners' extrinsics; it overrides the bag's /tf_static and a\n"
      "                     rig.json beside the bag (without --rig: /tf_static, else\n"
      "                     rig.json beside the bag, else the seed-003 build's mount, with a\n"
      "                     warning); a missing or malformed FILE fails the run\n"
      "  --topic T          the sweep topic (PointCloud2 or VelodyneScan) when the bag\n"
      "                     has several\n"
      "  --imu-topic T      the sensor_msgs/Imu topic when the bag has several\n"
      "  --no-imu           ignore the bag's IMU\n"
      "  --keep-reflections leave reflection ghosts in cloud.ply (the raw cloud)\n"
      "  --name NAME        process name kept in report.json\n"
      "  --config FILE      start from a saved configuration (report.json 'parameters')\n";
  c.flags.switches = {"skip-first", "loss-detection", "no-imu", "keep-reflections"};
  c.flags.options = {"out",       "interval", "fixed-interval", "profile", "rig",
                     "topic",     "imu-topic", "name",          "config"};
  c.run = runSlamCommand;
  return {c};
}

}  // namespace traverse::cli
