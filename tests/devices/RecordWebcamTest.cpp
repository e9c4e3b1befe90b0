// Issue 12: webcams in acquisition. A simulated backpack walk's front and back camera frames
// (engine/sim CameraModel: ray-cast scene, known motion blur) are written as Motion-JPEG
// videos (`traverse emulate webcam`'s writer) and played by `traverse record --webcam` like
// two live cameras, beside the VLP-16 emulator streaming the same walk's packets over
// 127.0.0.1. The recording's frames come at the file's rate, stamped at their grab, hold
// the simulator's pictures, read back in python3-rosbag, and give the SLAM's keyframes their
// front/back image pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "Loopback.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "devices/TimedScan.hpp"
#include "devices/Udp.hpp"
#include "devices/Webcam.hpp"
#include "devices/WebcamStream.hpp"
#include "devices/WebcamVideo.hpp"
#include "images/Focus.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "slam/Slam.hpp"

namespace traverse::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kWalkSeconds = 8.0;    // the simulated walk: 40 frames per camera at 5 Hz
constexpr double kRecordSeconds = 6.0;  // `traverse record --duration`: the files outlast it

// corridor-55m, backpack-vlp16 with its two 640x480 cameras at 5 Hz, raw packets only.
std::string cameraWalkSession() {
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.duration = kWalkSeconds;
  s.seed = 1;
  s.writeReference = false;
  s.cameras.enabled = true;
  s.velodynePoints = false;
  s.velodynePackets = true;
  return simulatedSession("corridor-55m", s);
}

// The image topic of camera `name` as the simulator and the recorder write it.
std::string cameraTopic(const std::string& name) {
  return "/camera/" + name + "/image_raw/compressed";
}

images::GreyImage grey(const std::vector<std::uint8_t>& jpeg) {
  auto g = images::decodeGrey(jpeg.data(), jpeg.size(), "frame");
  EXPECT_TRUE(g.ok()) << g.error().message;
  return g.ok() ? *g : images::GreyImage{};
}

// [dB] of b against a (same size), 8-bit peak.
double psnr(const images::GreyImage& a, const images::GreyImage& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = double(a.pixels[i]) - double(b.pixels[i]);
    se += d * d;
  }
  const double mse = se / double(a.pixels.size());
  return mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
}

std::uint16_t freePort() {
  auto probe = devices::UdpReceiver::bind({"127.0.0.1", 0});
  EXPECT_TRUE(probe.ok());
  return probe.ok() ? probe->port() : 0;
}

TEST(RecordWebcam, TwoVideoCamerasBesideTheVlp16AreRecordedAsTheSlamReadsThem) {
  const std::string session = cameraWalkSession();
  const std::string dir = scratchDir();
  const std::string exe = TRAVERSE_EXE;

  // The webcam emulator: the walk's frames as videos, through the CLI the demo uses.
  std::string out;
  ASSERT_EQ(runCommand(exe + " emulate webcam --from " + session + "/recording.bag --out " + dir +
                           "/videos",
                       &out),
            0)
      << out;
  auto videos = devices::writeCameraVideos(session + "/recording.bag", dir + "/check");
  ASSERT_TRUE(videos.ok()) << videos.error().message;
  ASSERT_EQ(videos->size(), 2u);
  for (const auto& v : *videos) {
    EXPECT_NEAR(v.rate, 5.0, 1e-6) << v.topic;  // the simulator's camera rate
    EXPECT_EQ(v.width, 640);
    EXPECT_EQ(v.height, 480);
    EXPECT_EQ(v.frames, 40u) << v.topic;  // every frame of 8 s at 5 Hz whose exposure fits
  }

  auto source = devices::loadVlp16Recording(session + "/recording.bag");
  ASSERT_TRUE(source.ok()) << source.error().message;
  const std::uint16_t port = freePort();
  const std::string bag = dir + "/live.bag";
  int recordExit = -1;
  std::thread recorder([&] {
    recordExit =
        runCommand(exe + " record --out " + bag + " --vlp16 127.0.0.1:" + std::to_string(port) +
                   " --vlp16-position-port -1 --webcam " + dir +
                   "/videos/front.avi:front --webcam " + dir + "/videos/back.avi" + " --duration " +
                   std::to_string(kRecordSeconds) + " > " + dir + "/record.log 2>&1");
  });
  for (int i = 0; i < 200 && !fs::exists(bag); ++i) {  // the devices open before the bag
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const bool opened = fs::exists(bag);
  if (opened) {
    devices::Vlp16EmulatorSettings e;
    e.data = {"127.0.0.1", port};
    e.positionPort = -1;
    e.duration = kRecordSeconds;
    auto sent = devices::runVlp16Emulator(*source, e);
    EXPECT_TRUE(sent.ok()) << sent.error().message;
  }
  recorder.join();  // `traverse record` ends by itself at --duration
  const std::string log = commandOutput("cat " + dir + "/record.log");
  std::cout << log;
  ASSERT_TRUE(opened) << log;
  ASSERT_EQ(recordExit, 0) << log;

  std::map<std::string, std::vector<ImageMessage>> frames;
  for (const std::string name : {"front", "back"}) {
    const std::string topic = cameraTopic(name);
    const auto& f = frames[topic] = readImages(bag, topic);
    ASSERT_GE(f.size(), 2u) << topic;
    // The video's frames (loadCameraFrames: the order the emulator wrote them), decoded once.
    auto video = devices::loadCameraFrames(session + "/recording.bag", topic);
    ASSERT_TRUE(video.ok()) << video.error().message;
    std::vector<images::GreyImage> truth;
    for (const auto& jpeg : video->images) truth.push_back(grey(jpeg));
    // None lost (seq == index below), so the count is the span's at 5 Hz; the span is the
    // recording's: measured 31 frames over 6.0 s for --duration 6. Bound: the span within
    // -1.0 / +0.5 s of the duration (the cameras start after the bag opens and stop up to a
    // loop turn and the VLP-16 receiver's join after it: a loaded machine shifts both ends).
    const double span = f.back().image.header.stamp.toSec() - f.front().image.header.stamp.toSec();
    EXPECT_EQ(f.size(), 1 + static_cast<std::size_t>(std::lround(span / 0.2))) << topic;
    EXPECT_GE(span, kRecordSeconds - 1.0) << topic;
    EXPECT_LE(span, kRecordSeconds + 0.5) << topic;
    double worst = 0, sum = 0, lowest = 99, neighbour = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto& m = f[i].image;
      EXPECT_EQ(m.format, "jpeg");
      EXPECT_EQ(m.header.frameId, "camera_" + name);
      EXPECT_EQ(m.header.seq, i) << "frames are played in order, none lost";
      EXPECT_DOUBLE_EQ(f[i].recordTime, m.header.stamp.toSec());
      const auto g = grey(m.data);
      EXPECT_EQ(g.width, 640);
      EXPECT_EQ(g.height, 480);
      // The picture is the simulator's frame of the same index (MJPG at 95, then the
      // recorder's JPEG at 85). Measured >= 41.4 dB (against the next frame <= 29.0 dB),
      // bound 35 dB.
      ASSERT_LT(i, truth.size());
      lowest = std::min(lowest, psnr(truth[i], g));
      if (i + 1 < truth.size()) {  // the next frame: what an off-by-one would match
        neighbour = std::max(neighbour, psnr(truth[i + 1], g));
      }
      if (i > 0) {
        const double dt = m.header.stamp.toSec() - f[i - 1].image.header.stamp.toSec();
        EXPECT_GT(dt, 0.0) << "stamps are monotonic";
        worst = std::max(worst, std::abs(dt - 0.2));
        sum += dt;
      }
    }
    const double mean = sum / double(f.size() - 1);
    std::cout << topic << ": " << f.size() << " frames, mean interval " << mean * 1e3
              << " ms, worst off the 200 ms interval by " << worst * 1e3 << " ms, lowest PSNR "
              << lowest << " dB against the simulator's frame (highest against the next frame "
              << neighbour << " dB)\n";
    // Measured 199.8-199.94 ms; bound 200 +- 10 ms (a stall is not caught up, so a loaded
    // machine lengthens the mean before it drops frames).
    EXPECT_NEAR(mean, 0.2, 0.010);
    // Measured 5.9-7.3 ms alone, 92-97 ms once beside a compile on the 2 cores: the jitter is
    // the machine's, not the recorder's. The claim is one stamp per captured frame, so the
    // bound is just under one interval (190 ms): a frame stamped a period late, early or
    // twice (a stamp taken when the JPEG is written, not at capture) fails it.
    EXPECT_LT(worst, 0.19);
    EXPECT_GT(lowest, 35.0);
    EXPECT_GT(lowest, neighbour);  // each frame is its own source frame, not a neighbour
  }

  // Each camera's connection is an event with what was opened.
  std::size_t connected = 0;
  for (const auto& text : readEvents(bag)) {
    const json e = json::parse(text);
    if (e.at("event") == "connected" &&
        e.at("device").get<std::string>().rfind("webcam_", 0) == 0) {
      ++connected;
      EXPECT_EQ(e.at("width"), 640);
      EXPECT_EQ(e.at("height"), 480);
      EXPECT_DOUBLE_EQ(e.at("rate").get<double>(), 5.0);
    }
  }
  EXPECT_EQ(connected, 2u);

  // python3-rosbag reads the camera messages as sensor_msgs/CompressedImage.
  const std::string script =
      "import rosbag, sys\n"
      "b = rosbag.Bag(sys.argv[1])\n"
      "n = {}\n"
      "for topic, m, t in b.read_messages():\n"
      "    if m._type == 'sensor_msgs/CompressedImage':\n"
      "        assert m.format == 'jpeg' and bytes(m.data[:2]) == b'\\xff\\xd8'\n"
      "        n[topic] = n.get(topic, 0) + 1\n"
      "print(n.get('/camera/front/image_raw/compressed', 0), "
      "n.get('/camera/back/image_raw/compressed', 0))\n";
  std::ofstream(dir + "/count.py") << script;
  std::size_t pyFront = 0, pyBack = 0;
  std::istringstream(commandOutput("/usr/bin/python3 " + dir + "/count.py " + bag)) >> pyFront >>
      pyBack;
  EXPECT_EQ(pyFront, frames.at(cameraTopic("front")).size());
  EXPECT_EQ(pyBack, frames.at(cameraTopic("back")).size());

  // The SLAM of the recording (LiDAR only: the recorder has no IMU) picks each keyframe's
  // front and back image from the recorded frames.
  slam::SlamConfig c;
  c.bagPath = bag;
  c.topic = "/velodyne_packets";
  c.useImu = false;
  c.removeReflections = false;
  auto result = slam::runSlam(c, dir + "/slam");
  ASSERT_TRUE(result.ok()) << result.error().message;
  std::ifstream treeFile(dir + "/slam/posetree.json");
  const json tree = json::parse(treeFile);
  const auto& keyframes = tree.at("keyframes");
  ASSERT_GE(keyframes.size(), 3u);  // ~5 s at 1.4 m/s, a node per metre
  std::size_t pairs = 0;
  for (const auto& k : keyframes) {
    std::set<std::string> cams;
    for (const auto& [camera, im] : k.at("images").items()) {
      cams.insert(camera);
      EXPECT_EQ(im.at("topic"), cameraTopic(camera));
      EXPECT_TRUE(fs::exists(dir + "/slam/" + im.at("file").get<std::string>()));
      // the chosen frame is one the recorder wrote
      const auto& recorded = frames.at(im.at("topic").get<std::string>());
      const double stamp = im.at("stamp").get<double>();
      EXPECT_TRUE(std::any_of(recorded.begin(), recorded.end(),
                              [&](const ImageMessage& f) {
                                return std::abs(f.image.header.stamp.toSec() - stamp) < 1e-6;
                              }))
          << camera << " at " << stamp;
    }
    pairs += cams == std::set<std::string>{"back", "front"} ? 1 : 0;
  }
  std::cout << keyframes.size() << " keyframes, " << pairs << " with a front/back image pair\n";
  EXPECT_EQ(pairs, keyframes.size());
}

// The driver alone: a file played at 40 Hz ends with an event after its 40 frames; a
// recorder's queue of 5 that nobody empties keeps 5 and counts the other 35 as drops.
TEST(RecordWebcam, AFileThatEndsIsAnEventAndAFullQueueCountsItsDrops) {
  const std::string session = cameraWalkSession();
  const std::string dir = scratchDir();
  auto videos = devices::writeCameraVideos(session + "/recording.bag", dir);
  ASSERT_TRUE(videos.ok()) << videos.error().message;
  devices::WebcamSettings ws;
  ws.source = videos->front().path;
  ws.fileRate = 40.0;
  ws.queueCapacity = 5;
  ws.captureQueue = 64;  // the encoder may lag: not this test's drops
  auto camera = devices::Webcam::open(ws);
  ASSERT_TRUE(camera.ok()) << camera.error().message;
  EXPECT_EQ((*camera)->kind(), devices::WebcamSourceKind::File);
  EXPECT_EQ((*camera)->width(), 640);
  EXPECT_DOUBLE_EQ((*camera)->rate(), 40.0);
  (*camera)->start();
  std::optional<devices::WebcamEvent> ended;
  for (int i = 0; i < 100 && !ended; ++i)
    ended = (*camera)->events().pop(std::chrono::milliseconds(50));
  (*camera)->stop();
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->event, "ended");
  EXPECT_EQ((*camera)->grabbed(), 40u);
  EXPECT_EQ((*camera)->encoded(), 40u);
  EXPECT_EQ((*camera)->captureDrops(), 0u);
  EXPECT_EQ((*camera)->queue().drops(), 35u);
  std::size_t kept = 0;
  while ((*camera)->queue().pop(std::chrono::milliseconds(0))) ++kept;
  EXPECT_EQ(kept, 5u);
}

// The walk's front frames served as Motion-JPEG over HTTP on 127.0.0.1 (the emulator
// `traverse emulate webcam --serve` runs) and recorded with --webcam URL until it ends.
struct StreamRun {
  Result<devices::RecordReport> report = Error::invalid("not run");
  devices::WebcamStreamReport served;
  double startedAt = 0;               // [s since 1970] the emulated camera's start
  std::map<std::string, json> first;  // webcam_front's first event of each kind
  std::vector<json> events;           // all of webcam_front's
};

StreamRun recordStream(devices::WebcamStreamSettings es, const std::string& bag) {
  StreamRun run;
  auto frames = devices::loadCameraFrames(cameraWalkSession() + "/recording.bag",
                                          "/camera/front/image_raw/compressed");
  EXPECT_TRUE(frames.ok()) << frames.error().message;
  if (!frames.ok()) return run;
  es.at = {"127.0.0.1", 0};
  std::mutex m;
  std::condition_variable listening;
  std::uint16_t port = 0;
  std::atomic<bool> done{false};
  es.ready = [&](std::uint16_t p) {
    std::lock_guard<std::mutex> lock(m);
    port = p;
    run.startedAt = devices::wallNow();
    listening.notify_all();
  };
  std::thread emulator([&] {
    auto r = devices::runWebcamStream(*frames, es);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (r.ok()) run.served = *r;
    done = true;
  });
  {
    std::unique_lock<std::mutex> lock(m);
    listening.wait_for(lock, std::chrono::seconds(5), [&] { return port != 0; });
  }
  devices::RecorderSettings rs;
  rs.out = bag;
  rs.webcams = {{"http://127.0.0.1:" + std::to_string(port) + "/", "front"}};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  rs.stopRequested = [&] { return done.load() || std::chrono::steady_clock::now() > deadline; };
  auto recorder = devices::Recorder::open(rs);
  if (recorder.ok()) {
    run.report = (*recorder)->run();
  } else {
    run.report = recorder.error();
  }
  emulator.join();
  if (!run.report.ok()) return run;
  for (const auto& text : readEvents(bag)) {
    const json e = json::parse(text);
    if (e.at("device") != "webcam_front") continue;
    run.events.push_back(e);
    run.first.emplace(e.at("event").get<std::string>(), e);
  }
  return run;
}

// The camera unplugged 2.5 s in for 2.5 s: the lost stream is an event, the silence is
// reported within 2 s, the camera is opened again within 2 s of coming back, the gap is
// recorded with its start and end, the rest recorded.
TEST(RecordWebcam, ANetworkCameraUnpluggedIsReportedAndReopened) {
  const std::string bag = scratchDir() + "/stream.bag";
  devices::WebcamStreamSettings es;
  es.closeAt = 2.5;
  es.closeFor = 2.5;
  const StreamRun run = recordStream(es, bag);
  const auto& report = run.report;
  const auto& served = run.served;
  const double startedAt = run.startedAt;
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_EQ(report->cameras.size(), 1u);
  const auto& cam = report->cameras[0];
  const double backAt = startedAt + es.closeAt + es.closeFor;
  // The events of the unplug (the end of the stream, as the emulator stops, may add a lost).
  const auto& seen = run.first;
  std::size_t lost = 0;
  for (const auto& e : run.events) {
    const double t = e.at("t").get<double>();
    if (e.at("event") == "lost" && t > startedAt + es.closeAt - 0.1 && t < backAt) ++lost;
  }
  EXPECT_EQ(lost, 1u);
  ASSERT_EQ(seen.count("reopened"), 1u);
  ASSERT_EQ(seen.count("silent"), 1u);
  ASSERT_EQ(seen.count("reconnected"), 1u);
  const json& silent = seen.at("silent");
  const json& back = seen.at("reconnected");
  const double reported =
      silent.at("detected_at").get<double>() - silent.at("gap_start").get<double>();
  const double reopened = back.at("gap_end").get<double>() - backAt;
  std::cout << "served " << served.framesSent << " frames to " << served.clients << " client(s) ("
            << served.refused << " hung up on while unplugged); recorded " << cam.frames << " in "
            << cam.openings << " openings; silence reported " << reported
            << " s after the last frame, frames again " << reopened
            << " s after the camera was back"
            << ", gap " << back.at("gap_s").get<double>() << " s\n";
  EXPECT_LT(reported, 2.0);  // measured 1.03-1.04 s (the 1 s silence + the writer's turn)
  EXPECT_LT(reopened, 2.0);  // measured 0.60-0.61 s (the driver retries every 1 s)
  EXPECT_GT(reopened, -0.1);
  EXPECT_EQ(cam.openings, 2u);
  EXPECT_EQ(cam.drops, 0u);
  // Every frame served was recorded, but for one in flight when the emulator stopped.
  EXPECT_LE(cam.frames, served.framesSent);
  EXPECT_GE(cam.frames + 1, served.framesSent);
  ASSERT_EQ(report->gaps.size(), 1u);
  EXPECT_GT(report->gaps[0].end, report->gaps[0].start);
  const auto recorded = readImages(bag, cameraTopic("front"));
  EXPECT_EQ(recorded.size(), cam.frames);
  for (std::size_t i = 1; i < recorded.size(); ++i) {
    EXPECT_GT(recorded[i].image.header.stamp.toSec(), recorded[i - 1].image.header.stamp.toSec());
  }
  EXPECT_EQ(grey(recorded.back().image.data).width, 640);
}

// The camera stalls 2 s in for 3 s (the connection open, no frame): the recorder reports the
// silence within 2 s, the driver gives the stream up after its 2 s read timeout (lost) and
// opens it again; frames are recorded again within 2 s of the camera's return.
TEST(RecordWebcam, AStalledNetworkCameraIsLostAndReopened) {
  const std::string bag = scratchDir() + "/stalled.bag";
  devices::WebcamStreamSettings es;
  es.silentAt = 2.0;
  es.silentFor = 3.0;
  const StreamRun run = recordStream(es, bag);
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& cam = run.report->cameras.at(0);
  ASSERT_EQ(run.first.count("silent"), 1u);
  ASSERT_EQ(run.first.count("lost"), 1u);
  ASSERT_EQ(run.first.count("reopened"), 1u);
  ASSERT_EQ(run.first.count("reconnected"), 1u);
  const json& silent = run.first.at("silent");
  const double lastFrame = silent.at("gap_start").get<double>();
  const double reported = silent.at("detected_at").get<double>() - lastFrame;
  const double lostAfter = run.first.at("lost").at("t").get<double>() - lastFrame;
  const double backAt = run.startedAt + es.silentAt + es.silentFor;
  const double again = run.first.at("reconnected").at("gap_end").get<double>() - backAt;
  std::cout << "served " << run.served.framesSent << " frames (" << run.served.silenced
            << " held back), recorded " << cam.frames << " in " << cam.openings
            << " openings; silence reported " << reported << " s after the last frame, the stream "
            << "given up " << lostAfter << " s after it, frames again " << again
            << " s after the camera's return\n";
  EXPECT_LT(reported, 2.0);   // measured 1.03 s, bound 2 s
  EXPECT_GT(lostAfter, 1.5);  // measured 2.01 s: the 2 s read timeout, not before
  EXPECT_LT(lostAfter, 3.0);
  EXPECT_LT(again, 2.0);  // measured 0.002 s (the reopened stream was waiting), bound 2 s
  EXPECT_GT(again, -0.1);
  EXPECT_EQ(cam.openings, 2u);
  EXPECT_EQ(cam.drops, 0u);
  EXPECT_EQ(run.report->gaps.size(), 1u);
}

TEST(RecordWebcam, ADeviceThatDoesNotOpenIsOneClearSentence) {
  const std::string dir = scratchDir();
  const std::string exe = TRAVERSE_EXE;
  std::string out;
  EXPECT_EQ(
      runCommand(exe + " record --out " + dir + "/a.bag --webcam /dev/video97 --duration 1", &out),
      1);
  EXPECT_NE(out.find("cannot open the webcam '/dev/video97'"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_FALSE(fs::exists(dir + "/a.bag"));
  EXPECT_EQ(runCommand(exe + " record --out " + dir + "/b.bag --webcam " + dir + "/none.avi", &out),
            1);
  EXPECT_NE(out.find("no video file"), std::string::npos) << out;
  std::ofstream(dir + "/text.avi") << "not a video\n";
  EXPECT_EQ(runCommand(exe + " record --out " + dir + "/c.bag --webcam " + dir + "/text.avi", &out),
            1);
  EXPECT_NE(out.find("holds no video"), std::string::npos) << out;
}

}  // namespace
}  // namespace traverse::test
