// traverse simulate SCENE --out DIR: a simulated survey with exact ground truth.
#include <iomanip>
#include <ostream>
#include <sstream>

#include "cli/Command.hpp"
#include "sim/Simulator.hpp"

namespace traverse::cli {
namespace {

// Parses a non-negative number option; false (and an error on ctx) when it is not one.
bool numberOption(const Args& args, const std::string& flag, double& value, Context& ctx) {
  const auto text = args.value(flag);
  if (!text) return true;
  std::istringstream in(*text);
  double v = 0;
  if (!(in >> v) || !in.eof() || !(v >= 0)) {
    fail(ctx, "simulate", "--" + flag + " needs a number >= 0, not '" + *text + "'", kExitUsage);
    return false;
  }
  value = v;
  return true;
}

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
          << ": " << r.duration << " s, " << r.pathLength << " m walked at "
          << std::setprecision(2) << r.speed << " m/s\n";
  ctx.out << "  sweeps      " << r.sweeps << " (" << r.points << " points of " << r.rays
          << " rays), " << r.imuMessages << " IMU messages\n";
  if (r.referencePoints > 0) ctx.out << "  reference   " << r.referencePoints << " points\n";
  for (const auto& f : r.files) ctx.out << "  wrote       " << f << '\n';
}

int runSimulate(const Args& args, Context& ctx) {
  if (args.has("list")) return listScenes(ctx);
  if (args.positional().size() != 1) {
    return fail(ctx, "simulate", "give one SCENE (a built-in name or a .json file)", kExitUsage);
  }
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, "simulate", "give --out DIR", kExitUsage);
  sim::SimulationSettings settings;
  settings.rig = args.value("rig").value_or("");
  double seed = 1, threads = 2;
  if (!numberOption(args, "duration", settings.duration, ctx) ||
      !numberOption(args, "seed", seed, ctx) || !numberOption(args, "threads", threads, ctx)) {
    return kExitUsage;
  }
  settings.seed = static_cast<std::uint64_t>(seed);
  settings.threads = static_cast<int>(threads);
  settings.writeReference = !args.has("no-reference");
  if (auto st = settings.validate(); !st) {
    return fail(ctx, "simulate", st.error().message, kExitUsage);
  }
  auto report = sim::simulate(args.positional().front(), *out, settings, ctx.progress);
  if (!report) {
    const bool usage = report.error().kind == ErrorKind::Invalid;
    return fail(ctx, "simulate", report.error().message, usage ? kExitUsage : kExitFailed);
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
      "       traverse simulate --list\n\n"
      "Walks an operator through SCENE (a built-in name, see --list, or a scene .json\n"
      "file) and writes into DIR:\n"
      "  recording.bag      ROS bag v2.0: /velodyne_points (PointCloud2 x y z intensity ring\n"
      "                     time, sensor frame, stamp = sweep start) and /imu (sensor_msgs/Imu)\n"
      "  trajectory_gt.tum  the true sensor poses (TUM: t x y z qx qy qz qw)\n"
      "  truth.json         the scene's named dimensions, each with its measuring height\n"
      "  gt_cloud.ply       dense labelled reference of the surfaces the sensor could see\n"
      "  --list             print the built-in scenes with their rigs\n"
      "  --rig R            rig to simulate (default: the scene's first simulated rig;\n"
      "                     this build simulates backpack-vlp16)\n"
      "  --duration S       seconds to record (default: the whole path)\n"
      "  --seed N           random seed for speed, noise and biases (default 1)\n"
      "  --threads N        worker threads (default 2)\n"
      "  --no-reference     skip gt_cloud.ply (the slowest output of a long session)\n";
  c.flags.switches = {"list", "no-reference"};
  c.flags.options = {"out", "rig", "duration", "seed", "threads"};
  c.run = runSimulate;
  return {c};
}

}  // namespace traverse::cli
