// traverse emulate vlp16 --from FILE: a VLP-16 on 127.0.0.1 sending a recording's packets;
// emulate hokuyo (SCIP 2.0 over TCP) and emulate rplidar (a pseudo-terminal) likewise.
#include <csignal>
#include <iomanip>
#include <ostream>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "cli/Command.hpp"
#include "devices/HokuyoEmulator.hpp"
#include "devices/Recorder.hpp"  // isWebcamName
#include "devices/PanTiltEmulator.hpp"
#include "devices/RplidarEmulator.hpp"
#include "devices/Vlp16Emulator.hpp"
#include "devices/WebcamStream.hpp"
#include "devices/WebcamVideo.hpp"

namespace traverse::cli {
namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

// "S,DUR" into two numbers.
bool pairOption(const std::string& text, double& a, double& b) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) return false;
  return parseNumber(text.substr(0, comma), a) && parseNumber(text.substr(comma + 1), b) &&
         a >= 0 && b > 0;
}

template <class T, class = void>
struct HasCloseWindow : std::false_type {};
template <class T>
struct HasCloseWindow<T, std::void_t<decltype(std::declval<T&>().closeAt)>> : std::true_type {};

// The fault windows every emulator takes: --silent-at S,DUR and (when the device can be
// unplugged) --close-at S,DUR. Settings without closeAt take only the first. False, with the
// message written, on a malformed value.
template <class Settings>
bool faultWindows(const Args& args, Context& ctx, Settings& s) {
  std::vector<std::tuple<const char*, double*, double*>> windows{{"silent-at", &s.silentAt, &s.silentFor}};
  if constexpr (HasCloseWindow<Settings>::value) {
    windows.emplace_back("close-at", &s.closeAt, &s.closeFor);
  }
  for (const auto& [name, at, length] : windows) {
    if (const auto v = args.value(name); v && !pairOption(*v, *at, *length)) {
      fail(ctx, "emulate",
           std::string("--") + name + " needs S,DUR (seconds, DUR > 0), not '" + *v + "'", kExitUsage);
      return false;
    }
  }
  return true;
}

// Ctrl-C and SIGTERM end the emulation (its `stop` returns true) while this lives.
class StopOnSignal {
 public:
  StopOnSignal() {
    gStop = 0;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
  }
  ~StopOnSignal() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  static bool stopped() { return gStop != 0; }
};

int runHokuyo(const Args& args, Context& ctx, const std::string& from) {
  devices::HokuyoEmulatorSettings s;
  double port = 10940, bad = 0;
  if (!numberOption(args, "port", port, ctx, "emulate") ||
      !numberOption(args, "duration", s.duration, ctx, "emulate") ||
      !numberOption(args, "bad-checksum-every", bad, ctx, "emulate")) {
    return kExitUsage;
  }
  if (port > 65535) return fail(ctx, "emulate", "the port is 0 to 65535", kExitUsage);
  s.at.host = args.value("host").value_or("127.0.0.1");
  s.at.port = static_cast<std::uint16_t>(port);
  s.badChecksumEvery = static_cast<std::size_t>(bad);
  s.repeat = args.has("loop");
  if (!faultWindows(args, ctx, s)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, "emulate", st.error());
  auto scans = devices::loadLaserScans(from, args.value("topic").value_or(""));
  if (!scans) return fail(ctx, "emulate", scans.error());
  const StopOnSignal signals;
  s.stop = StopOnSignal::stopped;
  s.ready = [&](std::uint16_t p) {
    ctx.err << "emulating a UTM-30LX (SCIP 2.0) on 127.0.0.1:" << p << " from " << from << " ("
            << scans->size() << " scans)\n";
  };
  auto report = devices::runHokuyoEmulator(*scans, s, ctx.progress);
  if (!report) return fail(ctx, "emulate", report.error());
  ctx.out << std::fixed << std::setprecision(2) << "sent " << report->scansSent << " scans to "
          << report->clients << " client(s) in " << report->seconds << " s";
  if (report->badChecksums > 0) ctx.out << ", " << report->badChecksums << " with a bad checksum";
  if (report->silenced > 0) ctx.out << ", " << report->silenced << " held back while silent";
  ctx.out << '\n';
  return kExitOk;
}

int runRplidar(const Args& args, Context& ctx, const std::string& from) {
  devices::RplidarEmulatorSettings s;
  double garbage = 0, bad = 0, baud = 115200;
  if (!numberOption(args, "duration", s.duration, ctx, "emulate") ||
      !numberOption(args, "garbage-every", garbage, ctx, "emulate") ||
      !numberOption(args, "bad-every", bad, ctx, "emulate") ||
      !numberOption(args, "baud", baud, ctx, "emulate")) {
    return kExitUsage;
  }
  s.baud = static_cast<int>(baud);
  s.garbageEvery = static_cast<std::size_t>(garbage);
  s.badEvery = static_cast<std::size_t>(bad);
  s.link = args.value("link").value_or("");
  if (const auto h = args.value("health")) {
    if (*h == "warning" || *h == "error") {
      s.healthStatus = *h == "warning" ? 1 : 2;
      s.healthError = 0x8001;
    } else if (*h != "good") {
      return fail(ctx, "emulate", "--health is good, warning or error, not '" + *h + "'", kExitUsage);
    }
  }
  if (!faultWindows(args, ctx, s)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, "emulate", st.error());
  auto scans = devices::loadLaserScans(from, args.value("topic").value_or("/scan_horizontal"));
  if (!scans) return fail(ctx, "emulate", scans.error());
  const StopOnSignal signals;
  s.stop = StopOnSignal::stopped;
  s.ready = [&](const std::string& tty) {
    ctx.err << "emulating an RPLidar A1 on " << tty << " (" << s.baud << " baud) from " << from
            << " (" << scans->size() << " scans): traverse record --rplidar " << tty << " ...\n";
    ctx.err.flush();
  };
  auto report = devices::runRplidarEmulator(*scans, s, ctx.progress);
  if (!report) return fail(ctx, "emulate", report.error());
  const auto& r = *report;
  ctx.out << std::fixed << std::setprecision(2) << "sent " << r.scansSent << " scans ("
          << r.samplesSent << " samples, " << r.capsulesSent << " express capsules, " << r.bytesSent
          << " bytes) in " << r.seconds << " s";
  if (r.damaged > 0) ctx.out << ", " << r.damaged << " damaged";
  if (r.garbageBytes > 0) ctx.out << ", " << r.garbageBytes << " garbage bytes";
  if (r.droppedBytes > 0) ctx.out << ", " << r.droppedBytes << " bytes nobody read";
  ctx.out << "; " << std::setprecision(0) << r.samplesPerSecond << " samples/s, "
          << r.samplesPerScan << " per scan, latest sample " << std::setprecision(1)
          << r.worstLateness * 1000 << " ms after its time\n";
  return kExitOk;
}

int runPanTilt(const Args& args, Context& ctx, const std::string& from) {
  devices::PanTiltEmulatorSettings s;
  double baud = s.baud, garbage = 0, bad = 0;
  if (!numberOption(args, "baud", baud, ctx, "emulate") ||
      !numberOption(args, "speed", s.speed, ctx, "emulate") ||
      !numberOption(args, "reset", s.resetSeconds, ctx, "emulate") ||
      !numberOption(args, "duration", s.duration, ctx, "emulate") ||
      !numberOption(args, "garbage-every", garbage, ctx, "emulate") ||
      !numberOption(args, "bad-every", bad, ctx, "emulate")) {
    return kExitUsage;
  }
  s.baud = static_cast<int>(baud);
  s.garbageEvery = static_cast<std::size_t>(garbage);
  s.badEvery = static_cast<std::size_t>(bad);
  s.link = args.value("link").value_or("");
  if (!faultWindows(args, ctx, s)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, "emulate", st.error());
  auto session = devices::loadPanTiltSession(from);
  if (!session) return fail(ctx, "emulate", session.error());
  const StopOnSignal signals;
  s.stop = StopOnSignal::stopped;
  s.ready = [&](const std::string& tty) {
    ctx.err << "emulating a pan-tilt LiDAR-Lite scanner on " << tty << " (" << s.baud
            << " baud) from " << from << " (" << session->stations.size() << " stations, "
            << session->packets.size() << " odometry packets): traverse record --pantilt " << tty
            << " ...\n";
    ctx.err.flush();
  };
  auto report = devices::runPanTiltEmulator(*session, s, ctx.progress);
  if (!report) return fail(ctx, "emulate", report.error());
  const auto& r = *report;
  ctx.out << std::fixed << std::setprecision(2) << "sent " << r.stationsSent << " stations ("
          << r.pointsSent << " points), " << r.packetsSent << " odometry packets, " << r.bytesSent
          << " bytes in " << r.seconds << " s (" << std::setprecision(0) << r.bytesPerSecond
          << " bytes/s)";
  if (r.stationsSkipped > 0) ctx.out << ", " << r.stationsSkipped << " stations not started";
  if (r.damaged > 0) ctx.out << ", " << r.damaged << " bad checksums";
  if (r.garbageBytes > 0) ctx.out << ", " << r.garbageBytes << " garbage bytes";
  ctx.out << "; the line held the survey back " << std::setprecision(1) << r.lag << " s\n";
  return kExitOk;
}

// A network camera on 127.0.0.1 serving one camera topic as Motion-JPEG over HTTP.
int serveWebcam(const Args& args, Context& ctx, const std::string& from) {
  devices::WebcamStreamSettings s;
  double port = 8080;
  if (!numberOption(args, "serve", port, ctx, "emulate") ||
      !numberOption(args, "duration", s.duration, ctx, "emulate")) {
    return kExitUsage;
  }
  if (port > 65535) return fail(ctx, "emulate", "the port is 0 to 65535", kExitUsage);
  s.at.port = static_cast<std::uint16_t>(port);
  s.loop = args.has("loop");
  if (!faultWindows(args, ctx, s)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, "emulate", st.error());
  auto frames = devices::loadCameraFrames(from, args.value("topic").value_or(""));
  if (!frames) return fail(ctx, "emulate", frames.error());
  const StopOnSignal signals;
  s.stop = StopOnSignal::stopped;
  s.ready = [&](std::uint16_t p) {
    ctx.err << "emulating a network camera on http://127.0.0.1:" << p << "/ from " << frames->topic
            << " (" << frames->images.size() << " frames at " << frames->rate
            << " Hz): traverse record --webcam http://127.0.0.1:" << p << "/ ...\n";
    ctx.err.flush();
  };
  auto report = devices::runWebcamStream(*frames, s, ctx.progress);
  if (!report) return fail(ctx, "emulate", report.error());
  ctx.out << std::fixed << std::setprecision(2) << "sent " << report->framesSent << " frames to "
          << report->clients << " client(s) in " << report->seconds << " s";
  if (report->silenced > 0) ctx.out << ", " << report->silenced << " held back while silent";
  if (report->refused > 0) ctx.out << ", " << report->refused << " client(s) hung up on while closed";
  ctx.out << '\n';
  return kExitOk;
}

// The webcam emulator: a bag's camera frames as videos 'record --webcam' plays (--out), or
// one camera served over HTTP (--serve).
int runWebcam(const Args& args, Context& ctx, const std::string& from) {
  if (args.has("serve")) return serveWebcam(args, ctx, from);
  const auto out = args.value("out");
  if (!out || out->empty()) {
    return fail(ctx, "emulate", "give --out DIR for the videos, or --serve PORT", kExitUsage);
  }
  auto videos = devices::writeCameraVideos(from, *out, ctx.progress);
  if (!videos) return fail(ctx, "emulate", videos.error());
  std::string flags;
  for (const auto& v : *videos) {
    ctx.out << std::fixed << std::setprecision(2) << "wrote " << v.path << ": " << v.frames
            << " frames " << v.width << "x" << v.height << " at " << v.rate << " Hz from " << v.topic
            << '\n';
    flags += " --webcam " + v.path + (devices::isWebcamName(v.camera) ? ":" + v.camera : "");
  }
  ctx.out << "record them with: traverse record ..." << flags << '\n';
  return kExitOk;
}

int runEmulate(const Args& args, Context& ctx) {
  const auto& pos = args.positional();
  if (pos.size() != 1)
    return fail(ctx, "emulate", "give one DEVICE (vlp16, hokuyo, rplidar, pantilt, webcam)", kExitUsage);
  if (pos[0] != "vlp16" && pos[0] != "hokuyo" && pos[0] != "rplidar" && pos[0] != "pantilt" &&
      pos[0] != "webcam") {
    return fail(ctx, "emulate",
                "unknown device '" + pos[0] + "' (devices: vlp16, hokuyo, rplidar, pantilt, webcam)",
                kExitUsage);
  }
  const auto from = args.value("from");
  if (pos[0] == "webcam") {
    if (!from || from->empty()) return fail(ctx, "emulate", "give --from BAG", kExitUsage);
    return runWebcam(args, ctx, *from);
  }
  if (pos[0] == "pantilt") {
    if (!from || from->empty()) return fail(ctx, "emulate", "give --from BAG", kExitUsage);
    return runPanTilt(args, ctx, *from);
  }
  if (pos[0] == "rplidar") {
    if (!from || from->empty()) return fail(ctx, "emulate", "give --from BAG", kExitUsage);
    return runRplidar(args, ctx, *from);
  }
  if (pos[0] == "hokuyo") {
    if (!from || from->empty()) return fail(ctx, "emulate", "give --from BAG", kExitUsage);
    return runHokuyo(args, ctx, *from);
  }
  if (!from || from->empty()) return fail(ctx, "emulate", "give --from FILE", kExitUsage);
  devices::Vlp16EmulatorSettings s;
  double port = 2368, positionPort = 8308, garbage = 0, bad = 0, delay = 0;
  if (!numberOption(args, "port", port, ctx, "emulate") ||
      !numberOption(args, "position-port", positionPort, ctx, "emulate", false) ||
      !numberOption(args, "rate", s.rate, ctx, "emulate") ||
      !numberOption(args, "duration", s.duration, ctx, "emulate") ||
      !numberOption(args, "garbage-every", garbage, ctx, "emulate") ||
      !numberOption(args, "bad-every", bad, ctx, "emulate") ||
      !numberOption(args, "delay", delay, ctx, "emulate")) {
    return kExitUsage;
  }
  if (port < 1 || port > 65535 || positionPort > 65535 || positionPort < -1) {
    return fail(ctx, "emulate", "ports are 1 to 65535 (--position-port -1: none)", kExitUsage);
  }
  s.data.host = args.value("host").value_or("127.0.0.1");
  s.data.port = static_cast<std::uint16_t>(port);
  s.positionPort = static_cast<int>(positionPort);
  s.garbageEvery = static_cast<std::size_t>(garbage);
  s.badEvery = static_cast<std::size_t>(bad);
  s.startDelay = delay;
  s.repeat = args.has("loop");
  if (!faultWindows(args, ctx, s)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, "emulate", st.error());
  auto recording = devices::loadVlp16Recording(*from);
  if (!recording) return fail(ctx, "emulate", recording.error());
  const StopOnSignal signals;
  s.stop = StopOnSignal::stopped;
  ctx.err << "emulating a VLP-16 on " << s.data.text() << " from " << *from << " ("
          << recording->size() << " datagrams)\n";
  auto report = devices::runVlp16Emulator(*recording, s, ctx.progress);
  if (!report) return fail(ctx, "emulate", report.error());
  ctx.out << std::fixed << std::setprecision(2) << "sent " << report->dataPackets
          << " data and " << report->positionPackets << " position packets in "
          << report->seconds << " s";
  if (report->silenced > 0) ctx.out << ", " << report->silenced << " held back while silent";
  if (report->bad > 0) ctx.out << ", " << report->bad << " broken";
  if (report->garbage > 0) ctx.out << ", " << report->garbage << " garbage datagrams";
  ctx.out << " (latest packet " << std::setprecision(1) << report->worstLateness * 1000
          << " ms after its time)\n";
  return kExitOk;
}

}  // namespace

std::vector<Command> emulateCommands() {
  Command c;
  c.name = "emulate";
  c.summary = "run a device emulator on 127.0.0.1 or a pseudo-terminal (vlp16, hokuyo, rplidar, pantilt, webcam)";
  c.help =
      "Usage: traverse emulate vlp16 --from FILE [--port P] [--position-port Q] [--rate X]\n"
      "                        [--silent-at S,DUR] [--garbage-every N] [--bad-every N]\n"
      "                        [--duration S] [--delay S] [--loop]\n\n"
      "Sends the VLP-16 packets of FILE over UDP to 127.0.0.1 at the pace they were recorded,\n"
      "byte for byte: a .pcap capture (data and position packets) or a bag with\n"
      "velodyne_msgs/VelodyneScan messages (e.g. 'traverse simulate ... --packets'). Only\n"
      "loopback destinations are accepted. Stops at the end of FILE, after --duration, or on\n"
      "Ctrl-C.\n"
      "  --from FILE          the recording to send\n"
      "  --port P             data port (default 2368)\n"
      "  --position-port Q    position port (default 8308; -1: do not send them)\n"
      "  --host ADDR          destination, a 127.x.x.x address (default 127.0.0.1)\n"
      "  --rate X             speed factor (default 1: real time)\n"
      "  --silent-at S,DUR    send nothing from S s into the recording for DUR s (unplugged)\n"
      "  --garbage-every N    a random datagram after every N data packets\n"
      "  --bad-every N        every Nth data packet with a broken block flag instead\n"
      "  --duration S         send only the first S s of the recording\n"
      "  --delay S            wait S s before the first packet\n"
      "  --loop               send FILE again when it ends, the sensor's clock running on\n"
      "                       (data packets' stamps moved on; position packets once), until\n"
      "                       --duration or Ctrl-C\n\n"
      "Usage: traverse emulate hokuyo --from BAG [--topic T] [--port P] [--silent-at S,DUR]\n"
      "                        [--close-at S,DUR] [--bad-checksum-every N] [--duration S]\n"
      "                        [--loop]\n\n"
      "A Hokuyo UTM-30LX on 127.0.0.1: a TCP SCIP 2.0 server (VV, PP, II, BM, QT, RS, TM, GD,\n"
      "MD, ME) sending the sensor_msgs/LaserScan messages of BAG at their pace (e.g. a\n"
      "'traverse simulate seminar-epochs --rig hokuyo-3' session's /scan_front).\n"
      "  --topic T            the LaserScan topic (needed when BAG has several)\n"
      "  --port P             TCP port (default 10940; 0: any, printed)\n"
      "  --silent-at S,DUR    no scans from S s into the recording for DUR s\n"
      "  --close-at S,DUR     close the link at S s and hang up on clients for DUR s\n"
      "  --bad-checksum-every N  every Nth scan with a broken checksum\n"
      "  --duration S         send only the first S s of scans\n"
      "  --loop               send the scans again when they end, the sensor's clock running\n"
      "                       on and the link kept up, until --duration or Ctrl-C\n\n"
      "Usage: traverse emulate rplidar --from BAG [--topic T] [--link PATH] [--silent-at S,DUR]\n"
      "                        [--close-at S,DUR] [--garbage-every N] [--bad-every N]\n"
      "                        [--health good|warning|error] [--baud B] [--duration S]\n\n"
      "A Slamtec RPLidar A1 on a pseudo-terminal, whose path is printed (give it to 'traverse\n"
      "record --rplidar'): STOP, RESET, SCAN, FORCE_SCAN, EXPRESS_SCAN, GET_INFO, GET_HEALTH,\n"
      "GET_SAMPLERATE, sending the LaserScans of BAG (a 'traverse simulate ... --rig rover-2d'\n"
      "session's /scan_horizontal) as clockwise revolutions at their pace, the line paced at\n"
      "the baud rate.\n"
      "  --topic T            the LaserScan topic (default /scan_horizontal)\n"
      "  --link PATH          keep a symlink PATH to the pseudo-terminal (it moves after --close-at)\n"
      "  --silent-at S,DUR    send and answer nothing from S s for DUR s (a stalled device)\n"
      "  --close-at S,DUR     close the pseudo-terminal at S s for DUR s (unplugged)\n"
      "  --garbage-every N    37 random bytes after every Nth scan\n"
      "  --bad-every N        every Nth node (check bit) or express capsule (checksum) broken\n"
      "  --health H           what GET_HEALTH reports: warning (kept), error (cleared by RESET)\n"
      "  --baud B             the line's pace (default 115200)\n"
      "  --duration S         send only the first S s of scans\n\n"
      "Usage: traverse emulate pantilt --from BAG [--link PATH] [--speed X] [--reset S]\n"
      "                        [--silent-at S,DUR] [--close-at S,DUR] [--garbage-every N]\n"
      "                        [--bad-every N] [--baud B] [--duration S]\n\n"
      "Seed 001's pan-tilt LiDAR-Lite scanner (an Arduino, 9600 8N1) on a pseudo-terminal, whose\n"
      "path is printed (give it to 'traverse record --pantilt'): the line protocol of\n"
      "docs/acquisition.md, sending the stations (/pantilt/points) and odometry packets\n"
      "(/odometry_packets) of BAG (a 'traverse simulate ... --rig static-pantilt' session) at\n"
      "their pace, the line paced at the baud rate (960 bytes/s: ~40 points/s); it boots for\n"
      "--reset s on each new pseudo-terminal and obeys M (modes) and G (start a station).\n"
      "  --link PATH          keep a symlink PATH to the pseudo-terminal (it moves after --close-at)\n"
      "  --speed X            run the survey and the line X times faster (default 1)\n"
      "  --reset S            the Arduino's boot time after opening (default 2 s)\n"
      "  --silent-at S,DUR    send and hear nothing from S s for DUR s (a stalled sketch)\n"
      "  --close-at S,DUR     close the pseudo-terminal at S s for DUR s (unplugged)\n"
      "  --garbage-every N    37 random bytes after every Nth line\n"
      "  --bad-every N        every Nth line with a broken checksum\n"
      "  --baud B             the line's pace (default 9600)\n"
      "  --duration S         send only the first S s of the survey\n\n"
      "Usage: traverse emulate webcam --from BAG --out DIR\n"
      "       traverse emulate webcam --from BAG --serve PORT [--topic T] [--silent-at S,DUR]\n"
      "                        [--close-at S,DUR] [--duration S] [--loop]\n\n"
      "Webcams as video files: every sensor_msgs/CompressedImage topic of BAG (a 'traverse\n"
      "simulate' backpack session's front and back cameras) written to DIR/<camera>.avi,\n"
      "Motion-JPEG at the topic's frame rate. 'traverse record --webcam DIR/front.avi' plays\n"
      "such a file like a live camera: paced at its rate, each frame stamped when grabbed.\n"
      "With --serve, a network camera on 127.0.0.1: one topic's frames as Motion-JPEG over\n"
      "HTTP (multipart/x-mixed-replace) at their rate, for 'traverse record --webcam\n"
      "http://127.0.0.1:PORT/'.\n"
      "  --out DIR            where to write the videos\n"
      "  --serve PORT         serve over HTTP on this port (0: any, printed)\n"
      "  --topic T            the camera topic to serve (default: the bag's first)\n"
      "  --silent-at S,DUR    send no frame from S s for DUR s (a stalled camera)\n"
      "  --close-at S,DUR     hang up at S s and on every client for DUR s (unplugged)\n"
      "  --duration S         serve only the first S s of frames\n"
      "  --loop               start again after the last frame (until --duration or Ctrl-C)\n";
  c.flags.options = {"from", "port", "position-port", "host", "rate", "silent-at",
                     "garbage-every", "bad-every", "duration", "delay", "topic",
                     "bad-checksum-every", "close-at", "link", "health", "baud", "speed", "reset",
                     "out", "serve"};
  c.flags.switches = {"loop"};
  c.run = runEmulate;
  return {c};
}

}  // namespace traverse::cli
