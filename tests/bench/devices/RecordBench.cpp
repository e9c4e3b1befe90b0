// bench_record [--duration S] [--dir DIR] [--rate X] [--no-slam] [--webcams]
//
// The issue-12 soak, first part: simulates corridor-55m for S seconds (default 60) as raw
// VLP-16 packets into DIR (reused when it already holds recording.bag), streams them with
// the emulator over 127.0.0.1 at real rate (or X times it) into the recorder in this
// process, and prints what was recorded against what was sent (every packet byte for byte),
// the kernel and queue drops, the queue's high water, and the CPU time the recording took;
// then the SLAM of the recording (with the session's IMU moved onto the host clock, as in
// tests/devices) against the SLAM of the simulator's own bag, on the same sweeps: ATE RMSE
// of both (the issue asks for a difference within 1 mm). With --webcams, two network cameras
// beside it (WebcamStream on 127.0.0.1: an 8 s simulated walk's front and back 640x480
// frames at 5 Hz, looped, as Motion-JPEG over HTTP) recorded with --webcam: frames per
// camera against rate x duration, their drops, and the CPU with them.

#include <atomic>
#include <memory>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <thread>

#include "BenchClock.hpp"
#include "devices/Recorder.hpp"
#include "devices/Vlp16Emulator.hpp"
#include "devices/WebcamStream.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "SessionImu.hpp"
#include "core/Trajectory.hpp"
#include "sim/Simulator.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"

using namespace traverse;

namespace {
using bench::cpuSeconds;
// Two looping HTTP cameras of an 8 s simulated walk's front and back frames; their URLs.
struct Cameras {
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  std::vector<devices::WebcamInput> inputs;
  double rate = 0.0;  // [Hz] of the frames served (the simulator's cameras)
  ~Cameras() {
    stop = true;
    for (auto& t : threads) t.join();
  }
};

bool startCameras(const std::string& dir, Cameras& cams) {
  const std::string session = dir + "/cameras";
  if (!std::filesystem::exists(session + "/recording.bag")) {
    sim::SimulationSettings s;
    s.rig = "backpack-vlp16";
    s.duration = 8.0;
    s.writeReference = false;
    s.velodynePoints = false;
    s.velodynePackets = true;
    if (auto r = sim::simulate("corridor-55m", session, s); !r) {
      std::cerr << r.error().message << '\n';
      return false;
    }
  }
  for (const std::string name : {"front", "back"}) {
    auto frames = devices::loadCameraFrames(session + "/recording.bag",
                                            "/camera/" + name + "/image_raw/compressed");
    if (!frames) {
      std::cerr << frames.error().message << '\n';
      return false;
    }
    cams.rate = frames->rate;
    auto port = std::make_shared<std::atomic<int>>(0);
    cams.threads.emplace_back([&cams, port, f = std::move(*frames)] {
      devices::WebcamStreamSettings ws;
      ws.at = {"127.0.0.1", 0};
      ws.loop = true;
      ws.stop = [&cams] { return cams.stop.load(); };
      ws.ready = [port](std::uint16_t p) { *port = p; };
      auto r = devices::runWebcamStream(f, ws);
      if (!r) std::cerr << r.error().message << '\n';
    });
    for (int i = 0; i < 500 && *port == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (*port == 0) return false;
    cams.inputs.push_back({"http://127.0.0.1:" + std::to_string(port->load()) + "/", name});
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 60, rate = 1;
  std::string dir = "/tmp/bench_record";
  bool slamToo = true, webcams = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-slam")) slamToo = false;
    if (!std::strcmp(argv[i], "--webcams")) webcams = true;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--duration")) duration = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--dir")) dir = argv[i + 1];
    if (!std::strcmp(argv[i], "--rate")) rate = std::atof(argv[i + 1]);
  }
  const std::string session = dir + "/sim";
  if (!std::filesystem::exists(session + "/recording.bag")) {
    sim::SimulationSettings s;
    s.rig = "backpack-vlp16";
    s.duration = duration;
    s.writeReference = false;
    s.cameras.enabled = false;
    s.velodynePoints = false;
    s.velodynePackets = true;
    auto r = sim::simulate("corridor-55m", session, s);
    if (!r) {
      std::cerr << r.error().message << '\n';
      return 1;
    }
  }
  auto source = devices::loadVlp16Recording(session + "/recording.bag");
  if (!source) {
    std::cerr << source.error().message << '\n';
    return 1;
  }
  devices::RecorderSettings rs;
  rs.out = dir + "/live.bag";
  rs.vlp16 = devices::Endpoint{"127.0.0.1", 0};
  rs.vlp16PositionPort = -1;
  std::atomic<bool> sent{false};
  auto sentAt = std::chrono::steady_clock::now();
  rs.stopRequested = [&] {
    return sent && std::chrono::steady_clock::now() - sentAt > std::chrono::milliseconds(1500);
  };
  Cameras cameras;
  if (webcams) {
    if (!startCameras(dir, cameras)) return 1;
    rs.webcams = cameras.inputs;
  }
  auto recorder = devices::Recorder::open(rs);
  if (!recorder) {
    std::cerr << recorder.error().message << '\n';
    return 1;
  }
  devices::Vlp16EmulatorSettings es;
  es.data = {"127.0.0.1", (*recorder)->vlp16Port()};
  es.positionPort = -1;
  es.rate = rate;
  es.startDelay = 0.3;
  devices::Vlp16EmulatorReport emitted;
  const double cpu0 = cpuSeconds();
  std::thread sender([&] {
    auto r = devices::runVlp16Emulator(*source, es);
    if (r) emitted = *r;
    sentAt = std::chrono::steady_clock::now();
    sent = true;
  });
  auto report = (*recorder)->run();
  sender.join();
  const double cpu = cpuSeconds() - cpu0;
  if (!report) {
    std::cerr << report.error().message << '\n';
    return 1;
  }
  // Every packet, in order, byte for byte.
  std::size_t k = 0, mismatches = 0;
  auto bag = BagReader::open(rs.out);
  if (!bag) return 1;
  BagQuery q;
  q.topics = {"/velodyne_packets"};
  (void)bag->read(q, [&](const BagMessageView& m) -> Status {
    auto scan = ros::decode<msg::VelodyneScan>(m.data, m.size);
    if (!scan) return scan.error();
    for (const auto& p : scan->packets) {
      if (k >= source->size() || !std::equal(p.data.begin(), p.data.end(), (*source)[k].bytes.begin())) {
        ++mismatches;
      }
      ++k;
    }
    return {};
  });
  const auto& r = *report;
  std::cout << std::fixed << std::setprecision(2) << "corridor-55m " << duration << " s at "
            << rate << "x: sent " << emitted.dataPackets << " packets in " << emitted.seconds
            << " s (worst " << emitted.worstLateness * 1e3 << " ms late)\n"
            << "recorded " << r.dataPackets << " packets in " << r.scans << " scans; "
            << mismatches << " differ from the source, " << source->size() - std::min(k, source->size())
            << " missing\n"
            << "kernel drops " << r.kernelDrops << ", queue drops " << r.queueDrops
            << ", queue high water " << r.queueHighWater << " of " << rs.queueCapacity
            << ", receive buffer " << r.receiveBuffer / 1024 << " KiB\n"
            << "CPU (emulator + receiver + writer" << (webcams ? " + 2 HTTP cameras, their capture and JPEG" : "")
            << "): " << cpu << " s for " << r.seconds << " s, " << 100 * cpu / r.seconds
            << " % of one core\n";
  for (const auto& c : r.cameras) {
    std::cout << "webcam " << c.name << ": " << c.frames << " frames (" << cameras.rate << " Hz x "
              << r.seconds << " s = " << cameras.rate * r.seconds << "), " << c.drops
              << " dropped, " << c.badFrames << " bad, " << c.openings << " opening(s)\n";
  }
  bool recordedAll = mismatches == 0 && k == source->size() && r.kernelDrops + r.queueDrops == 0;
  // A camera kept up: no drop, one opening, and rate x duration frames within 10 % (measured
  // 160 and 161 for 5 Hz x 32.1 s).
  for (const auto& c : r.cameras) {
    recordedAll = recordedAll && c.drops == 0 && c.openings == 1 &&
                  double(c.frames) >= 0.9 * cameras.rate * r.seconds;
  }
  if (!slamToo) return recordedAll ? 0 : 1;

  // The SLAM on the same sweeps: the simulator's bag starts at its first IMU message, after
  // the first sweep's stamp, so its SLAM leaves that sweep out; the recording's too.
  auto simStamps = test::scanStamps(session + "/recording.bag");
  auto liveStamps = test::scanStamps(rs.out);
  if (!simStamps || !liveStamps || liveStamps->firstPacket.size() != simStamps->firstPacket.size()) {
    std::cerr << "the recording's scans do not pair with the simulator's\n";
    return 1;
  }
  const double offset = liveStamps->firstPacket[0] - simStamps->firstPacket[0];
  std::size_t first = 0;
  while (first < simStamps->firstPacket.size() &&
         simStamps->firstPacket[first] < simStamps->bagStart) {
    ++first;
  }
  const std::string merged = dir + "/live-imu.bag";
  if (auto st = test::addSessionImu(rs.out, session + "/recording.bag", offset, merged); !st) {
    std::cerr << st.error().message << '\n';
    return 1;
  }
  auto truth = readTum(session + "/trajectory_gt.tum");
  if (!truth) return 1;
  auto poses = truth->poses();
  for (auto& p : poses) p.time += offset;
  const Trajectory shifted(poses);
  auto ate = [&](const std::string& bagPath, const std::string& out, const Trajectory& t,
                 double from) -> double {
    slam::SlamConfig c;
    c.bagPath = bagPath;
    c.topic = "/velodyne_packets";
    c.removeReflections = false;
    if (from > 0) {
      auto b = BagReader::open(bagPath);
      if (!b) return -1;
      c.intervals = {{from - b->info().start.toSec(), 1e6}};
    }
    auto result = slam::runSlam(c, out);
    if (!result) {
      std::cerr << result.error().message << '\n';
      return -1;
    }
    auto e = slam::absoluteTrajectoryError(result->trajectory, t);
    return e ? e->rmse : -1;
  };
  const double a = ate(session + "/recording.bag", dir + "/slam-sim", *truth, 0.0);
  const double b = ate(merged, dir + "/slam-live", shifted, liveStamps->firstPacket[first] - 0.01);
  std::cout << std::setprecision(3) << "SLAM ATE RMSE: simulator's bag " << a * 1e3
            << " mm, recording " << b * 1e3 << " mm, difference " << std::abs(a - b) * 1e3
            << " mm\n";
  return (recordedAll && a >= 0 && b >= 0 && std::abs(a - b) <= 0.001) ? 0 : 1;
}
