// traverse simulate SCENE --out DIR: a simulated survey with exact ground truth.
// traverse simulate --model FILE --out DIR [--path P] [--model-scale S] [--floor Z]: of a
// design model.
#include <iomanip>
#include <ostream>
#include <sstream>

#include <filesystem>

#include "cli/Command.hpp"
#include "io/recording/RecordingExport.hpp"
#include "sim/ModelScene.hpp"
#include "sim/Simulator.hpp"

namespace traverse::cli {
namespace {

int listScenes(Context& ctx) {
  for (const auto& s : sim::builtinScenes()) {
    std::string rigs;
    for (const auto& r : s.rigs) rigs += (rigs.empty() ? "" : ",") + r;
    ctx.out << std::left << std::setw(18) << s.name << ' ' << std::setw(26) << rigs << ' '
            << s.description << '\n';
  }
  return kExitOk;
}

void printReport(const sim::SimulationReport& r, Context& ctx) {
  ctx.out << std::fixed << std::setprecision(1) << "simulated " << r.scene << " with " << r.rig
          << ": " << r.duration << " s, " << r.pathLength << " m walked at " << std::setprecision(2)
          << r.speed << " m/s\n";
  if (r.sweeps > 0) {
    ctx.out << "  sweeps      " << r.sweeps << " (" << r.points << " points of " << r.rays
            << " rays)\n";
  }
  if (r.packets > 0) ctx.out << "  packets     " << r.packets << " VLP-16 data packets\n";
  if (r.imuMessages > 0) ctx.out << "  imu         " << r.imuMessages << " IMU messages\n";
  if (r.stations > 0) {
    ctx.out << "  stations    " << r.stations << " pan-tilt scans (" << r.points << " points of "
            << r.rays << " rays), " << r.odometryMessages << " odometry messages\n";
  }
  if (r.scans > 0) {
    ctx.out << "  scans       " << r.scans << " LaserScans, " << r.odometryMessages
            << " odometry messages\n";
  }
  if (r.images > 0) ctx.out << "  images      " << r.images << " camera frames (JPEG)\n";
  if (r.referencePoints > 0) ctx.out << "  reference   " << r.referencePoints << " points\n";
  for (const auto& e : r.losses) {
    ctx.out << std::setprecision(3) << "  loss        " << sim::lossKindName(e.kind)
            << " at t=" << e.time << " (+" << std::setprecision(2) << e.time - r.startTime
            << " s) for " << e.duration << " s\n";
  }
  if (r.skippedMessages > 0) {
    ctx.out << "  skipped     " << r.skippedMessages << " messages (jump)\n";
  }
  for (const auto& f : r.files) ctx.out << "  wrote       " << f << '\n';
}

// --packets [only|also]: the switch's optional word arrives as a positional argument.
std::vector<std::string> sceneArguments(const Args& args, bool& packetsOnly) {
  std::vector<std::string> rest;
  packetsOnly = false;
  for (const auto& p : args.positional()) {
    if (args.has("packets") && (p == "only" || p == "also")) {
      packetsOnly = packetsOnly || p == "only";
      continue;
    }
    rest.push_back(p);
  }
  return rest;
}

// --model FILE: the design model as the scene (its warnings go to the error stream).
Result<sim::Scene> modelScene(const Args& args, const sim::ModelSceneSettings& ms, Context& ctx) {
  auto model = sim::loadModelScene(*args.value("model"), ms);
  if (!model) return model.error();
  for (const auto& w : model->warnings) ctx.err << "traverse simulate: warning: " << w << '\n';
  ctx.out << "model " << model->scene.name << ": " << model->elements << " elements, "
          << model->faces << " triangles, floor at " << model->scene.floorZ << " m"
          << (model->defaultPath ? ", default walk along its longer axis" : "") << '\n';
  return std::move(model->scene);
}

int runSimulate(const Args& args, Context& ctx) {
  if (args.has("list")) return listScenes(ctx);
  bool packetsOnly = false;
  const auto scenes = sceneArguments(args, packetsOnly);
  const bool model = args.has("model");
  for (const char* modelOnly : {"path", "model-scale", "floor"}) {
    if (!model && args.has(modelOnly)) {
      return fail(ctx, "simulate", std::string("--") + modelOnly + " needs --model", kExitUsage);
    }
  }
  if (model && !scenes.empty()) {
    return fail(ctx, "simulate", "give a SCENE or --model FILE, not both", kExitUsage);
  }
  if (!model && scenes.size() != 1) {
    return fail(ctx, "simulate", "give one SCENE (a built-in name or a .json file)", kExitUsage);
  }
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, "simulate", "give --out DIR", kExitUsage);
  sim::SimulationSettings settings;
  settings.rig = args.value("rig").value_or("");
  double seed = 1, threads = 2, epoch = 1;
  if (!numberOption(args, "duration", settings.duration, ctx, "simulate") ||
      !numberOption(args, "seed", seed, ctx, "simulate") ||
      !numberOption(args, "threads", threads, ctx, "simulate") ||
      !numberOption(args, "epoch", epoch, ctx, "simulate") ||
      !numberOption(args, "pantilt-step", settings.pantilt.stepDeg, ctx, "simulate")) {
    return kExitUsage;
  }
  if (epoch != static_cast<int>(epoch)) {
    return fail(ctx, "simulate", "--epoch needs a whole number (1, 2, ...)", kExitUsage);
  }
  settings.epoch = static_cast<int>(epoch);
  settings.seed = static_cast<std::uint64_t>(seed);
  settings.threads = static_cast<int>(threads);
  settings.writeReference = !args.has("no-reference");
  settings.cameras.enabled = !args.has("no-cameras");
  settings.people = !args.has("no-people");
  settings.velodynePackets = args.has("packets");
  settings.velodynePoints = !packetsOnly;
  const std::string format = args.value("format").value_or("bag");
  if (format != "bag" && format != "rosbag2" && format != "mcap" && format != "pcap") {
    return fail(ctx, "simulate", "--format takes bag, rosbag2, mcap or pcap, not '" + format + "'",
                kExitUsage);
  }
  // The other formats carry no camera images (no CDR image encoder yet): none are rendered.
  if (format != "bag") settings.cameras.enabled = false;
  if (format == "pcap") {  // a pcap holds the raw packets only
    settings.velodynePackets = true;
    settings.velodynePoints = false;
  }
  if (const auto loss = args.value("loss")) {
    auto kinds = sim::parseLossKinds(*loss);
    if (!kinds) return fail(ctx, "simulate", kinds.error().message, kExitUsage);
    settings.loss.kinds = *kinds;
  }
  if (auto st = settings.validate(); !st) {
    return fail(ctx, "simulate", st.error().message, kExitUsage);
  }
  sim::ModelSceneSettings ms;
  ms.path = args.value("path").value_or("");
  if (!numberOption(args, "model-scale", ms.scale, ctx, "simulate") ||
      !numberOption(args, "floor", ms.floorZ, ctx, "simulate", false)) {
    return kExitUsage;
  }
  auto report = [&]() -> Result<sim::SimulationReport> {
    if (!model) return sim::simulate(scenes.front(), *out, settings, ctx.progress);
    auto scene = modelScene(args, ms, ctx);
    if (!scene) return scene.error();
    return sim::simulate(*scene, *out, settings, ctx.progress);
  }();
  if (!report) return fail(ctx, "simulate", report.error());
  if (format != "bag") {
    // The walk is written as a ROS 1 bag, then message for message in the asked format.
    namespace fs = std::filesystem;
    const std::string bag = (fs::path(*out) / "recording.bag").string();
    const std::string target =
        (fs::path(*out) / (format == "mcap"      ? "recording.mcap"
                           : format == "rosbag2" ? "recording_rosbag2"
                                                 : "recording.pcap")).string();
    std::error_code ec;
    fs::remove_all(target, ec);
    ExportSettings es;
    es.format = format;
    auto exported = exportRecording(bag, target, es, ctx.progress);
    if (!exported) return fail(ctx, "simulate", exported.error());
    fs::remove(bag, ec);
    for (auto& f : report->files) {
      if (f == bag) f = target;
    }
    printReport(*report, ctx);
    ctx.out << "  format      " << format << ": " << exported->messages
            << (format == "pcap" ? " packets" : " messages") << '\n';
    for (const auto& t : exported->leftOut) ctx.out << "  left out    " << t << '\n';
    return kExitOk;
  }
  printReport(*report, ctx);
  return kExitOk;
}

}  // namespace

std::vector<Command> simulateCommands() {
  Command c;
  c.name = "simulate";
  c.summary = "record a simulated survey of a scene, with exact ground truth";
  c.help =
      "Usage: traverse simulate SCENE --out DIR [--rig R] [--duration S] [--seed N]\n"
      "                         [--loss occlusion|spin|jump[,...]] [--no-cameras]\n"
      "                         [--epoch E] [--pantilt-step DEG] [--no-people]\n"
      "                         [--packets [only]] [--format bag|rosbag2|mcap|pcap]\n"
      "       traverse simulate --model FILE --out DIR [--path P] [--model-scale S]\n"
      "                         [--floor Z] [--rig R] [...the flags above]\n"
      "       traverse simulate --list\n\n"
      "Walks an operator through SCENE (a built-in name, see --list, or a scene .json\n"
      "file) and writes into DIR:\n"
      "  recording.bag      ROS bag v2.0. backpack-vlp16: /velodyne_points (PointCloud2 x y z\n"
      "                     intensity ring time, stamp = sweep start), /imu, and JPEG frames on\n"
      "                     /camera/front/image_raw/compressed, "
      "/camera/back/image_raw/compressed.\n"
      "                     rover-2d: /scan_horizontal, /scan_vertical (LaserScan), /odom, /imu\n"
      "                     hokuyo-3: /scan_front, /scan_left, /scan_right (LaserScan), /odom,\n"
      "                     /imu\n"
      "                     static-pantilt: /pantilt/points (a PointCloud2 per station), /odom,\n"
      "                     /odometry_packets (std_msgs/String 'O,<cm>,<deg>')\n"
      "  images.json        per camera frame: topic, stamp, blurLength [px], sharpness\n"
      "  losses.json        injected loss events {kind, time, duration, ...} (empty without "
      "--loss)\n"
      "  rig.json           the rig's sensor frames and extrinsics\n"
      "  trajectory_gt.tum  the true sensor poses (TUM: t x y z qx qy qz qw)\n"
      "  truth.json         the scene's named dimensions, each with its measuring height, and\n"
      "                     the epoch's changes (name, class, added|removed, box)\n"
      "  stations.json      static-pantilt: station scan windows, true poses, odometry packets\n"
      "  gt_cloud.ply       dense labelled reference of the surfaces the sensor could see\n"
      "  --list             print the built-in scenes with their rigs\n"
      "  --model FILE       survey a design model instead of a scene: an IFC model (read\n"
      "                     through IFC++: its elements with the openings cut, spaces left\n"
      "                     out, in metres by the file's unit) or any OBJ, glTF, GLB, STL or\n"
      "                     PLY mesh. Every triangle is a surface,\n"
      "                     labelled by its element's name (door, window, column, glass) or\n"
      "                     its normal (floor, ceiling, wall); gt_cloud.ply samples them. No\n"
      "                     truth dimensions, no people. Metres; a model wider than 500 units\n"
      "                     is warned as looking like millimetres\n"
      "  --model-scale S    model units to metres (0.001 for millimetres; default 1; an\n"
      "                     IFC's own unit is applied first)\n"
      "  --path P           the walk through the model: a built-in scene's name (its path) or\n"
      "                     a .json file with the scene JSON's \"path\": [[x, y], ...] and\n"
      "                     optional \"stations\" (a scene file is one); default: a straight\n"
      "                     walk along the model box's longer horizontal axis through the\n"
      "                     middle of the other, from 10 % to 90 % of its length\n"
      "  --floor Z          the floor top [m] (default: the lowest large face facing up)\n"
      "  --rig R            rig to simulate (default: the scene's first simulated rig;\n"
      "                     this build simulates backpack-vlp16, rover-2d, hokuyo-3 and\n"
      "                     static-pantilt)\n"
      "  --epoch E          survey epoch of a scene with epochs (seminar-epochs: 1 or 2;\n"
      "                     default 1)\n"
      "  --pantilt-step DEG static-pantilt raster step (default 1 deg as seed 001: 181 x 91\n"
      "                     points, ~5.5 min per station at 50 points/s; 5 deg: 703, 14 s)\n"
      "  --duration S       seconds to record (default: the whole path)\n"
      "  --seed N           random seed for speed, noise and biases (default 1)\n"
      "  --threads N        worker threads (default 2)\n"
      "  --no-reference     skip gt_cloud.ply (the slowest output of a long session)\n"
      "  --loss K[,K...]    inject what makes SLAM lose track: occlusion (lidar covered 3 s),\n"
      "                     spin (a full turn at ~3.3 rad/s in 2 s), jump (the recording skips\n"
      "                     while the platform moves 1.5 m); times go to losses.json;\n"
      "                     static-pantilt: occlusion only, during a station scan\n"
      "  --no-cameras       do not render the webcams (backpack-vlp16)\n"
      "  --packets [only]   backpack-vlp16: also (only: instead of /velodyne_points) write the\n"
      "                     raw VLP-16 data packets on /velodyne_packets, one\n"
      "                     velodyne_msgs/VelodyneScan of 75 packets per sweep\n"
      "  --format F         the recording's format: bag (recording.bag, the default), rosbag2\n"
      "                     (recording_rosbag2/: a ROS 2 bag folder, sqlite3 storage), mcap\n"
      "                     (recording.mcap, zstd chunks, as rosbag2 writes it) or pcap\n"
      "                     (recording.pcap: the raw VLP-16 packets as VeloView records them;\n"
      "                     implies --packets only; no IMU). ROS 2 formats carry PointCloud2,\n"
      "                     Imu and VelodyneScan in CDR; other topics are left out (listed);\n"
      "                     no camera frames are rendered for them\n"
      "  --no-people        survey the scene without its walking people (hall-glass has four;\n"
      "                     they are never part of gt_cloud.ply or truth.json)\n";
  c.flags.switches = {"list", "no-reference", "no-cameras", "no-people", "packets"};
  c.flags.options = {"out",   "rig",         "duration", "seed",  "threads",      "loss",  "epoch",
                     "model", "model-scale", "path",     "floor", "pantilt-step", "format"};
  c.run = runSimulate;
  return {c};
}

}  // namespace traverse::cli
