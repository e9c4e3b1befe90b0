// traverse record --out SESSION.bag --vlp16 HOST:PORT [--webcam SOURCE]...: record live
// devices crash-safely.
#include <csignal>
#include <iomanip>
#include <ostream>

#include "cli/Command.hpp"
#include "devices/Recorder.hpp"
#include "devices/RigFile.hpp"

namespace traverse::cli {
namespace {

volatile std::sig_atomic_t gStop = 0;
volatile std::sig_atomic_t gMark = 0;
void onSignal(int) { gStop = 1; }
void onMark(int) { gMark = 1; }

// --webcam SOURCE[:NAME], repeatable: unnamed ones are front, back, camera3, ... in order.
// Given any, they replace a rig file's cameras.
bool webcamOptions(const Args& args, devices::RecorderSettings& s, Context& ctx) {
  if (!args.values("webcam").empty()) s.webcams.clear();
  for (const auto& v : args.values("webcam")) {
    devices::WebcamInput w{v, ""};
    const auto colon = v.rfind(':');
    if (colon != std::string::npos && colon > 0) {
      const std::string name = v.substr(colon + 1);
      if (devices::isWebcamName(name)) w = {v.substr(0, colon), name};
    }
    if (w.name.empty()) w.name = devices::defaultWebcamName(s.webcams.size());
    s.webcams.push_back(w);
  }
  double quality = s.webcamQuality;
  if (!numberOption(args, "webcam-quality", quality, ctx, "record")) return false;
  s.webcamQuality = static_cast<int>(quality);
  return true;
}

int runRecord(const Args& args, Context& ctx) {
  if (!args.positional().empty()) {
    return fail(ctx, "record", "unexpected argument '" + args.positional()[0] + "'", kExitUsage);
  }
  devices::RecorderSettings s;
  if (const auto rig = args.value("rig")) {  // its devices; the device flags add or replace
    auto fromRig = devices::readRigDevices(*rig);
    if (!fromRig) return fail(ctx, "record", fromRig.error());
    s = *fromRig;
    s.monitorOnly = false;
  }
  s.out = args.value("out").value_or("");
  if (s.out.empty()) return fail(ctx, "record", "give --out SESSION.bag", kExitUsage);
  double positionPort = s.vlp16PositionPort, minFreeMb = 256;
  if (!numberOption(args, "duration", s.duration, ctx, "record") ||
      !numberOption(args, "min-free", minFreeMb, ctx, "record") ||
      !numberOption(args, "vlp16-position-port", positionPort, ctx, "record", false)) {
    return kExitUsage;
  }
  if (positionPort < -1 || positionPort > 65535) {
    return fail(ctx, "record", "--vlp16-position-port is 0 to 65535, or -1 for none", kExitUsage);
  }
  s.vlp16PositionPort = static_cast<int>(positionPort);
  s.minFreeBytes = static_cast<std::uint64_t>(minFreeMb * 1024 * 1024);
  if (const auto v = args.value("vlp16")) {
    auto e = devices::parseEndpoint(*v, 2368);
    if (!e) return fail(ctx, "record", "--vlp16: " + e.error().message, kExitUsage);
    s.vlp16 = *e;
  }
  if (const auto h = args.value("hokuyo")) {
    auto e = devices::parseEndpoint(*h, 10940);
    if (!e) return fail(ctx, "record", "--hokuyo: " + e.error().message, kExitUsage);
    s.hokuyo = *e;
  }
  s.rplidar = args.value("rplidar").value_or(s.rplidar);
  if (const auto mode = args.value("rplidar-mode")) {
    if (*mode != "scan" && *mode != "express") {
      return fail(ctx, "record", "--rplidar-mode is scan or express, not '" + *mode + "'", kExitUsage);
    }
    s.rplidarExpress = *mode == "express";
  }
  s.pantilt = args.value("pantilt").value_or(s.pantilt);
  if (!numberOption(args, "pantilt-reset", s.pantiltResetSeconds, ctx, "record")) return kExitUsage;
  if (!webcamOptions(args, s, ctx)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, "record", st.error());
  // Polled by the recorder's loop (set before open(): the recorder keeps a copy of the
  // settings): Ctrl-C or SIGTERM stops, SIGUSR1 adds a marker event.
  gStop = 0;
  gMark = 0;
  devices::Recorder* live = nullptr;
  std::size_t marks = 0;
  s.stopRequested = [&live, &marks] {
    if (gMark != 0 && live != nullptr) {
      gMark = 0;
      live->mark("marker " + std::to_string(++marks));
    }
    return gStop != 0;
  };
  auto recorder = devices::Recorder::open(s);
  if (!recorder) return fail(ctx, "record", recorder.error());
  live = recorder->get();
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGUSR1, onMark);
  ctx.err << "recording to " << s.out << ":";
  if (s.vlp16) {
    ctx.err << " vlp16 on " << s.vlp16->text() << " (position port "
            << (*recorder)->vlp16PositionPort() << ")";
  }
  if (s.hokuyo) ctx.err << " hokuyo at " << s.hokuyo->text();
  if (!s.rplidar.empty()) ctx.err << " rplidar on " << s.rplidar;
  if (!s.pantilt.empty()) ctx.err << " pantilt on " << s.pantilt;
  for (const auto& w : s.webcams) ctx.err << " webcam " << w.name << " from " << w.source;
  ctx.err << (s.duration > 0 ? "" : ", Ctrl-C stops") << '\n';
  auto report = (*recorder)->run(ctx.progress);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGUSR1, SIG_DFL);
  if (!report) return fail(ctx, "record", report.error());
  const auto& r = *report;
  ctx.out << std::fixed << std::setprecision(1) << "recorded " << s.out << " for " << r.seconds
          << " s" << (r.stoppedForDisk ? " (stopped: the disk is nearly full)" : "") << "\n";
  if (s.vlp16) {
    ctx.out << "  vlp16       " << r.dataPackets << " data packets in " << r.scans << " scans, "
            << r.positionPackets << " position packets\n";
  }
  if (s.hokuyo) {
    ctx.out << "  hokuyo      " << r.hokuyoScans << " scans, " << r.hokuyoChecksumErrors
            << " dropped for a bad checksum, " << r.hokuyoConnections << " connection(s)\n";
  }
  if (!s.rplidar.empty()) {
    ctx.out << "  rplidar     " << r.rplidarScans << " scans, " << r.rplidarBadNodes << " damaged nodes, "
            << r.rplidarBadCapsules << " bad capsules, " << r.rplidarSkippedBytes << " stray bytes, "
            << r.rplidarSessions << " opening(s) of the line, " << r.rplidarResets << " reset(s)\n";
  }
  if (!s.pantilt.empty()) {
    ctx.out << "  pantilt     " << r.pantiltStations << " stations (" << r.pantiltPoints << " points, "
            << r.pantiltLostPoints << " lost), " << r.pantiltPackets << " odometry packets, "
            << r.pantiltBadChecksums << " bad checksums, " << r.pantiltBadLines << " bad lines, "
            << r.pantiltSessions << " opening(s) of the line\n";
  }
  for (const auto& c : r.cameras) {
    ctx.out << "  webcam " << c.name << ": " << c.frames << " frames " << c.width << "x" << c.height << " on " << c.topic << ", " << c.drops
            << " dropped for a full queue, " << c.badFrames << " bad, " << c.openings
            << " opening(s) of " << c.source << '\n';
  }
  ctx.out << "  drops       " << r.kernelDrops << " by the kernel, " << r.queueDrops
          << " by the queue (at most " << r.queueHighWater << " waiting; kernel receive buffer "
          << r.receiveBuffer / 1024 << " KiB)\n"
          << "  bad         " << r.badPackets << " datagrams that were no packet\n"
          << "  gaps        " << r.gaps.size() << '\n'
          << "  markers     " << r.markers << '\n';
  for (const auto& g : r.gaps) {
    ctx.out << std::setprecision(3) << "    " << g.device << " silent from " << g.start;
    if (g.end > 0) {
      ctx.out << " to " << g.end << " (" << g.end - g.start << " s)\n";
    } else {
      ctx.out << " until the end\n";
    }
  }
  return kExitOk;
}

}  // namespace

std::vector<Command> recordCommands() {
  Command c;
  c.name = "record";
  c.summary = "record live devices (or their emulators) to a crash-safe bag";
  c.help =
      "Usage: traverse record --out SESSION.bag [--vlp16 HOST:PORT] [--hokuyo HOST:PORT]\n"
      "                       [--rplidar TTY [--rplidar-mode scan|express]]\n"
      "                       [--pantilt TTY [--pantilt-reset S]]\n"
      "                       [--webcam SOURCE[:NAME]]... [--webcam-quality Q]\n"
      "                       [--duration S] [--vlp16-position-port Q] [--min-free MB]\n"
      "                       [--rig rig.json]\n\n"
      "Writes /velodyne_packets (velodyne_msgs/VelodyneScan, one message per revolution,\n"
      "the packets byte for byte), /scan (sensor_msgs/LaserScan from a Hokuyo over SCIP 2.0,\n"
      "its clock synchronised by TM), /scan_horizontal (sensor_msgs/LaserScan from an RPLidar A1\n"
      "over serial, one message per revolution, as a simulated rover-2d session has it),\n"
      "/pantilt/points (sensor_msgs/PointCloud2, one per station of a pan-tilt LiDAR-Lite\n"
      "scanner over serial) and /odometry_packets (std_msgs/String 'O,cm,deg'), as a simulated\n"
      "static-pantilt session has them, /camera/NAME/image_raw/compressed\n"
      "(sensor_msgs/CompressedImage, a JPEG per webcam frame stamped at its grab, as a\n"
      "simulated backpack session has its front and back cameras: the SLAM's image pairs),\n"
      "and /traverse/events (std_msgs/String JSON: connected, silent, reconnected with the\n"
      "gap's start and end, drops, bad packets, PPS state, a webcam's end or loss).\n"
      "A chunk is flushed every 0.5 s, so a crash loses at most the last second;\n"
      "'traverse bag reindex' repairs such a bag. A device silent for 1 s is reported.\n"
      "SIGUSR1 (kill -USR1 PID) adds a marker event (\"marker N\"); Ctrl-C or SIGTERM stops.\n"
      "  --out FILE               the bag to write, or an MCAP file (FILE.mcap: journalled\n"
      "                           crash-safely to FILE.mcap.bag, written as MCAP at the stop)\n"
      "  --vlp16 HOST:PORT        listen for VLP-16 data packets here (port default 2368)\n"
      "  --vlp16-position-port Q  its position packets (default 8308; -1: none)\n"
      "  --hokuyo HOST:PORT       a Hokuyo UTM-30LX's SCIP 2.0 TCP address (port default 10940)\n"
      "  --rplidar TTY            an RPLidar A1's serial line (/dev/ttyUSB0, or the path\n"
      "                           'traverse emulate rplidar' prints), 115200 8N1\n"
      "  --rplidar-mode M         scan (5-byte nodes, default) or express (84-byte capsules)\n"
      "  --pantilt TTY            a pan-tilt LiDAR-Lite scanner's serial line (/dev/ttyACM0, or\n"
      "                           the path 'traverse emulate pantilt' prints), 9600 8N1\n"
      "  --pantilt-reset S        wait up to S s for its Arduino's boot banner (default 2.5)\n"
      "  --webcam SOURCE[:NAME]   a webcam: a V4L2 device (0, /dev/video0), a video file (played\n"
      "                           at its frame rate like a live camera: 'traverse emulate webcam'\n"
      "                           makes one from a simulated session) or a URL (rtsp://...);\n"
      "                           repeatable; NAME front (the first by default), back (the\n"
      "                           second), or any letters, digits and _\n"
      "  --webcam-quality Q       JPEG quality of the recorded frames, 1-100 (default 85)\n"
      "  --duration S             stop after S s (default: at Ctrl-C)\n"
      "  --min-free MB            stop cleanly when the disk has less free space (default 256)\n"
      "  --rig FILE               the devices of a rig file's \"devices\" object (what the\n"
      "                           window's Save Rig writes; docs/acquire.md); the device flags\n"
      "                           add to them or replace them\n";
  c.flags.options = {"out", "vlp16", "vlp16-position-port", "hokuyo", "rplidar", "rplidar-mode",
                     "pantilt", "pantilt-reset", "webcam", "webcam-quality", "duration", "min-free",
                     "rig"};
  c.run = runRecord;
  return {c};
}

}  // namespace traverse::cli
