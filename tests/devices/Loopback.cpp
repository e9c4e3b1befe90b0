#include "Loopback.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "SimSessions.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::test {

std::string corridorPacketSession() {
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.duration = 20.0;
  s.seed = 1;
  s.writeReference = false;
  s.cameras.enabled = false;
  s.velodynePoints = false;
  s.velodynePackets = true;
  return simulatedSession("corridor-55m", s);
}

std::string roverLabSession() {
  sim::SimulationSettings s;
  s.rig = "rover-2d";
  s.duration = 12.0;
  s.writeReference = false;
  return simulatedSession("lab-13m", s);
}

std::string hokuyoSeminarSession() {
  sim::SimulationSettings s;
  s.rig = "hokuyo-3";
  s.duration = 8.0;
  s.writeReference = false;
  return simulatedSession("seminar-epochs", s);
}

LoopbackRun recordOverLoopback(const std::vector<devices::EmulatedDatagram>& recording,
                               devices::Vlp16EmulatorSettings emulator, const std::string& bag,
                               bool positionPackets,
                               const std::function<void(devices::RecorderSettings&)>& configure,
                               const std::function<void(devices::Recorder&)>& opened) {
  LoopbackRun run;
  std::atomic<bool> sent{false};
  std::atomic<std::int64_t> sentAtMs{0};
  auto nowMs = [] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  devices::RecorderSettings rs;
  rs.out = bag;
  rs.vlp16 = devices::Endpoint{"127.0.0.1", 0};
  rs.vlp16PositionPort = positionPackets ? 0 : -1;
  const auto deadline = nowMs() + 1000 * 600;  // a bound should the emulator never finish
  if (configure) configure(rs);
  rs.stopRequested = [&] { return (sent && nowMs() - sentAtMs > 1500) || nowMs() > deadline; };
  auto recorder = devices::Recorder::open(rs);
  EXPECT_TRUE(recorder.ok()) << recorder.error().message;
  if (!recorder.ok()) return run;
  if (opened) opened(**recorder);
  emulator.data = {"127.0.0.1", (*recorder)->vlp16Port()};
  emulator.positionPort = positionPackets ? (*recorder)->vlp16PositionPort() : -1;
  if (emulator.startDelay == 0) emulator.startDelay = 0.3;
  std::thread sender([&] {
    auto r = devices::runVlp16Emulator(recording, emulator);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (r.ok()) run.sent = *r;
    sentAtMs = nowMs();
    sent = true;
  });
  Progress progress([](double, const std::string&) {},
                    [&](const std::string& m) { run.warnings.push_back(m); });
  auto report = (*recorder)->run(progress);
  sender.join();
  EXPECT_TRUE(report.ok()) << report.error().message;
  if (report.ok()) run.recorded = *report;
  return run;
}

Result<devices::RecordReport> recordFromPty(
    const std::function<void(const std::function<void(const std::string&)>& ready)>& emulate,
    devices::RecorderSettings settings,
    const std::function<void(devices::RecorderSettings&, const std::string& tty)>& attach,
    double limitSeconds) {
  std::mutex m;
  std::string tty;
  std::atomic<bool> done{false};
  std::thread emulator([&] {
    emulate([&](const std::string& path) {
      std::lock_guard<std::mutex> lock(m);
      if (tty.empty()) tty = path;
    });
    done = true;
  });
  auto path = [&] {
    std::lock_guard<std::mutex> lock(m);
    return tty;
  };
  for (int i = 0; i < 200 && path().empty() && !done; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  Result<devices::RecordReport> report =
      Error::io("the emulator opened no pseudo-terminal within 2 s");
  if (!path().empty()) {
    attach(settings, path());
    const auto started = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point doneAt{};
    settings.stopRequested = [&] {
      const auto now = std::chrono::steady_clock::now();
      if (done && doneAt == std::chrono::steady_clock::time_point{}) doneAt = now;
      return (done && now - doneAt > std::chrono::milliseconds(500)) ||
             now - started > std::chrono::duration<double>(limitSeconds);
    };
    auto recorder = devices::Recorder::open(settings);
    report = recorder.ok() ? (*recorder)->run() : Result<devices::RecordReport>(recorder.error());
  }
  emulator.join();
  return report;
}

namespace {
void readTopic(const std::string& bagPath, const std::string& topic,
               const std::function<void(const BagMessageView&)>& fn) {
  auto bag = BagReader::open(bagPath);
  ASSERT_TRUE(bag.ok()) << bag.error().message;
  BagQuery q;
  q.topics = {topic};
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    fn(m);
    return {};
  });
  ASSERT_TRUE(st.ok()) << st.error().message;
}
}  // namespace

std::vector<ScanMessage> readScans(const std::string& bag) {
  std::vector<ScanMessage> out;
  readTopic(bag, "/velodyne_packets", [&](const BagMessageView& m) {
    auto scan = ros::decode<msg::VelodyneScan>(m.data, m.size);
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    out.push_back({m.time.toSec(), std::move(*scan)});
  });
  return out;
}

std::vector<ImageMessage> readImages(const std::string& bag, const std::string& topic) {
  std::vector<ImageMessage> out;
  readTopic(bag, topic, [&](const BagMessageView& m) {
    auto image = ros::decode<msg::CompressedImage>(m.data, m.size);
    ASSERT_TRUE(image.ok()) << image.error().message;
    out.push_back({m.time.toSec(), std::move(*image)});
  });
  return out;
}

std::vector<msg::LaserScan> readLaserScans(const std::string& bag, const std::string& topic) {
  std::vector<msg::LaserScan> out;
  readTopic(bag, topic, [&](const BagMessageView& m) {
    auto scan = ros::decode<msg::LaserScan>(m.data, m.size);
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    out.push_back(std::move(*scan));
  });
  return out;
}

std::vector<std::string> readEvents(const std::string& bag) {
  std::vector<std::string> out;
  readTopic(bag, "/traverse/events", [&](const BagMessageView& m) {
    auto text = ros::decodeString(m.data, m.size);
    ASSERT_TRUE(text.ok()) << text.error().message;
    out.push_back(std::move(*text));
  });
  return out;
}

std::size_t countEvents(const std::string& bag, const std::string& name) {
  std::size_t n = 0;
  for (const auto& text : readEvents(bag)) n += nlohmann::json::parse(text)["event"] == name;
  return n;
}

GapEvents firstGapEvents(const std::string& bag) {
  GapEvents g;
  for (const auto& text : readEvents(bag)) {
    const auto ev = nlohmann::json::parse(text);
    if (ev["event"] == "silent" && g.detectedAt == 0) {
      g.silentFrom = ev["gap_start"];
      g.detectedAt = ev["detected_at"];
    } else if (ev["event"] == "reconnected" && g.reconnectedAt == 0) {
      g.reconnectedFrom = ev["gap_start"];
      g.reconnectedAt = ev["gap_end"];
    }
  }
  return g;
}

}  // namespace traverse::test
