// Issue 12: `kill -9` of the real `traverse record` binary mid-session. After `traverse bag
// reindex` the bag opens in python3-rosbag and holds every message older than 1 s before
// the kill: for the VLP-16 the recorded scans are an unbroken prefix of what the emulator
// sent, byte for byte; for a serial device (the RPLidar on a pseudo-terminal) and the
// Hokuyo over TCP no scan is missing between the first and the last; for the pan-tilt
// scanner (a pseudo-terminal) the stations and odometry packets are a prefix of the survey,
// each station whole; for each the last arrived less than 1 s before the kill.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "Loopback.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "devices/HokuyoEmulator.hpp"
#include "devices/PanTiltEmulator.hpp"
#include "devices/RplidarEmulator.hpp"
#include "devices/Udp.hpp"

namespace traverse::test {
namespace {

namespace fs = std::filesystem;

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pidText, name, state;
  stat >> pidText >> name >> state;
  return state != "Z";
}

// Starts `traverse record ARGS --out BAG` in the background; its pid (0 when it did not
// start), once the bag exists (the devices are opened before it).
pid_t startRecorder(const std::string& args, const std::string& bag, const std::string& dir) {
  const std::string exe = TRAVERSE_EXE;
  if (runCommand(exe + " record --out " + bag + " " + args + " > " + dir + "/record.log 2>&1 & echo $! > " +
                 dir + "/pid") != 0) {
    return 0;
  }
  pid_t pid = 0;
  std::ifstream(dir + "/pid") >> pid;
  for (int i = 0; i < 200 && pid > 0 && !fs::exists(bag); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return fs::exists(bag) ? pid : 0;
}

// SIGKILL, then waits (2 s at most) until the process is gone.
bool killNine(pid_t pid) {
  if (::kill(pid, SIGKILL) != 0) return false;
  for (int i = 0; i < 100 && alive(pid); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return !alive(pid);
}

// `traverse record ARGS --out DIR/killed.bag` started (then `started()`, if given), left to
// run `seconds`, then killed with SIGKILL: the bag and the kill's wall time; `killed` false
// (and the reason) when the recorder did not start or did not die.
struct Killed {
  std::string bag, failure;
  double at = 0.0;
  bool killed = false;
};

Killed killAfter(const std::string& args, double seconds, const std::string& dir,
                 const std::function<void()>& started = {}) {
  Killed k;
  k.bag = dir + "/killed.bag";
  const pid_t pid = startRecorder(args, k.bag, dir);
  if (pid <= 0) {
    k.failure = "traverse record did not start (" + dir + "/record.log)";
    return k;
  }
  if (started) started();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  k.at = wallNow();
  k.killed = killNine(pid);
  if (!k.killed) k.failure = "traverse record survived kill -9";
  return k;
}

// A serial emulator's first pty, waited for (2 s at the most) as `ready` reports it.
class FirstTty {
 public:
  std::function<void(const std::string&)> ready() {
    return [this](const std::string& path) {
      std::lock_guard<std::mutex> lock(m_);
      if (tty_.empty()) tty_ = path;
    };
  }
  std::string wait() {
    for (int i = 0; i < 200 && path().empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return path();
  }

 private:
  std::string path() {
    std::lock_guard<std::mutex> lock(m_);
    return tty_;
  }
  std::mutex m_;
  std::string tty_;
};

// python3-rosbag's count of `topic`'s messages in `bag`, the record time of the last one and
// the number of /traverse/events messages.
struct PythonCount {
  std::size_t messages = 0, events = 0;
  double last = 0.0;
};

PythonCount countWithPythonRosbag(const std::string& bag, const std::string& topic,
                                  const std::string& dir) {
  const std::string script =
      "import rosbag, sys\n"
      "b = rosbag.Bag(sys.argv[1])\n"
      "n = 0; last = 0; ev = 0\n"
      "for topic, m, t in b.read_messages():\n"
      "    if topic == sys.argv[2]:\n"
      "        n += 1; last = t.to_sec()\n"
      "    elif topic == '/traverse/events': ev += 1\n"
      "print(n, repr(last), ev)\n";
  std::ofstream(dir + "/count.py") << script;
  PythonCount c;
  std::istringstream(commandOutput("/usr/bin/python3 " + dir + "/count.py " + bag + " " + topic)) >>
      c.messages >> c.last >> c.events;
  return c;
}

// After `traverse bag reindex` of the killed recorder's `bag`: python3-rosbag reads as many
// LaserScans on `topic` as the engine, more than `atLeast`, none missing between the first
// and the last (consecutive stamps one period of `source` apart; a lost scan leaves two) and
// the last recorded less than 1 s before `killedAt`.
void expectLaserScansUpToTheKill(const std::string& bag, const std::string& topic,
                                 const std::vector<msg::LaserScan>& source, double killedAt,
                                 std::size_t atLeast, const std::string& dir) {
  const std::string fixed = dir + "/fixed.bag";
  std::string out;
  ASSERT_EQ(runCommand(std::string(TRAVERSE_EXE) + " bag reindex " + bag + " --out " + fixed, &out), 0)
      << out;
  const auto py = countWithPythonRosbag(fixed, topic, dir);
  const auto recorded = readLaserScans(fixed, topic);
  ASSERT_FALSE(recorded.empty());
  EXPECT_EQ(py.messages, recorded.size());
  EXPECT_GE(py.events, 1u);
  const double period = source[1].header.stamp.toSec() - source[0].header.stamp.toSec();
  double widest = 0.0;
  for (std::size_t i = 1; i < recorded.size(); ++i) {
    widest = std::max(widest, recorded[i].header.stamp.toSec() - recorded[i - 1].header.stamp.toSec());
  }
  const double lost = killedAt - py.last;
  std::cout << "killed " << recorded.size() << " scans in on " << topic << "; python3-rosbag reads "
            << py.messages << " scans and " << py.events << " events; widest stamp step "
            << widest << " s (period " << period << " s); the last scan arrived " << lost
            << " s before the kill\n";
  EXPECT_GT(recorded.size(), atLeast);
  EXPECT_LT(widest, 1.5 * period);
  EXPECT_GE(lost, 0.0);
  EXPECT_LT(lost, 1.0);
}

TEST(RecordVlp16, KillNineLosesAtMostTheLastSecond) {
  const std::string session = corridorPacketSession();
  const std::string dir = scratchDir();
  auto source = devices::loadVlp16Recording(session + "/recording.bag");
  ASSERT_TRUE(source.ok()) << source.error().message;

  std::uint16_t port = 0;
  {
    auto probe = devices::UdpReceiver::bind({"127.0.0.1", 0});
    ASSERT_TRUE(probe.ok());
    port = probe->port();
  }
  const std::string exe = TRAVERSE_EXE;
  // The recorder binds first, then the emulator sends: killed 7 s into the 20 s session.
  std::atomic<bool> stop{false};
  std::thread sender;
  devices::Vlp16EmulatorSettings e;
  e.data = {"127.0.0.1", port};
  e.positionPort = -1;
  e.stop = [&] { return stop.load(); };
  const Killed k = killAfter(
      "--vlp16 127.0.0.1:" + std::to_string(port) + " --vlp16-position-port -1 --duration 60",
      7.0, dir, [&] { sender = std::thread([&] { (void)devices::runVlp16Emulator(*source, e); }); });
  stop = true;
  if (sender.joinable()) sender.join();
  ASSERT_TRUE(k.killed) << k.failure;
  const std::string& bag = k.bag;
  const double killedAt = k.at;

  const std::string fixed = dir + "/fixed.bag";
  std::string out;
  ASSERT_EQ(runCommand(exe + " bag reindex " + bag + " --out " + fixed, &out), 0) << out;

  // python3-rosbag opens the repaired bag and counts what it holds.
  const auto py = countWithPythonRosbag(fixed, "/velodyne_packets", dir);
  const std::size_t pyScans = py.messages, pyEvents = py.events;
  const double pyLast = py.last;

  const auto recorded = readScans(fixed);
  const auto simulated = readScans(session + "/recording.bag");
  ASSERT_FALSE(recorded.empty());
  EXPECT_EQ(pyScans, recorded.size());
  EXPECT_GE(pyEvents, 1u);  // recording_started, connected
  EXPECT_DOUBLE_EQ(pyLast, recorded.back().recordTime);
  ASSERT_LE(recorded.size(), simulated.size());
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    const auto &a = recorded[i].scan, &b = simulated[i].scan;
    ASSERT_EQ(a.packets.size(), b.packets.size()) << "scan " << i;
    for (std::size_t p = 0; p < a.packets.size(); ++p) {
      ASSERT_TRUE(a.packets[p].data == b.packets[p].data) << "scan " << i << " packet " << p;
    }
  }
  const double lost = killedAt - recorded.back().recordTime;
  std::cout << "killed " << recorded.size() << " scans in; python3-rosbag reads " << pyScans
            << " scans and " << pyEvents << " events; the last scan arrived " << lost
            << " s before the kill\n";
  EXPECT_GE(lost, 0.0);
  EXPECT_LT(lost, 1.0);  // flushed every 0.5 s: ~0.6 s at worst with the writer's 0.1 s turn
}


// The RPLidar A1 on a pseudo-terminal (roverLabSession, as the RPLidar recording tests
// stream it), recorded by the real binary and killed 6 s in.
TEST(RecordRplidar, KillNineLosesAtMostTheLastSecond) {
  const std::string session = roverLabSession();
  auto scans = devices::loadLaserScans(session + "/recording.bag", "/scan_horizontal");
  ASSERT_TRUE(scans.ok()) << scans.error().message;
  ASSERT_GT(scans->size(), 50u);
  const std::string dir = scratchDir();

  FirstTty tty;
  std::atomic<bool> stop{false};
  devices::RplidarEmulatorSettings e;
  e.stop = [&] { return stop.load(); };
  e.ready = tty.ready();
  std::thread emulator([&] { (void)devices::runRplidarEmulator(*scans, e); });
  const std::string path = tty.wait();
  const Killed k = path.empty() ? Killed{"", "the emulator opened no pty"}
                                : killAfter("--rplidar " + path + " --duration 60", 6.0, dir);
  stop = true;
  emulator.join();
  ASSERT_TRUE(k.killed) << k.failure;
  expectLaserScansUpToTheKill(k.bag, "/scan_horizontal", *scans, k.at, 15, dir);  // ~6 s at 5.5 Hz
}

// The front UTM-30LX over TCP on 127.0.0.1 (hokuyoSeminarSession), killed 5 s in.
TEST(RecordHokuyo, KillNineLosesAtMostTheLastSecond) {
  auto scans = devices::loadLaserScans(hokuyoSeminarSession() + "/recording.bag", "/scan_front");
  ASSERT_TRUE(scans.ok()) << scans.error().message;
  ASSERT_GT(scans->size(), 250u);
  const std::string dir = scratchDir();
  std::atomic<int> port{-1};
  std::atomic<bool> stop{false};
  devices::HokuyoEmulatorSettings e;
  e.at = {"127.0.0.1", 0};
  e.ready = [&](std::uint16_t p) { port = p; };
  e.stop = [&] { return stop.load(); };
  std::thread emulator([&] { (void)devices::runHokuyoEmulator(*scans, e); });
  for (int i = 0; i < 200 && port < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const Killed k =
      port < 0 ? Killed{"", "the emulator did not listen"}
               : killAfter("--hokuyo 127.0.0.1:" + std::to_string(port.load()) + " --duration 60", 5.0, dir);
  stop = true;
  emulator.join();
  ASSERT_TRUE(k.killed) << k.failure;
  expectLaserScansUpToTheKill(k.bag, "/scan", *scans, k.at, 100, dir);  // ~5 s at 40 Hz
}

// The pan-tilt LiDAR-Lite on a pseudo-terminal: the 5-degree flat-4-rooms survey the
// pan-tilt recording tests stream (at 20 times the true line and clock), recorded by the
// real binary and killed 5 s in. The stations and odometry packets
// in the repaired bag are the survey's first ones, none missing, each station whole.
TEST(RecordPanTilt, KillNineLosesAtMostTheLastSecond) {
  sim::SimulationSettings s;  // RecordPanTiltTest's survey(5.0): the same cached session
  s.rig = "static-pantilt";
  s.seed = 1;
  s.pantilt.stepDeg = 5.0;
  s.writeReference = false;
  auto survey = devices::loadPanTiltSession(simulatedSession("flat-4-rooms", s) + "/recording.bag");
  ASSERT_TRUE(survey.ok()) << survey.error().message;
  ASSERT_EQ(survey->stations.size(), 11u);
  const std::string dir = scratchDir();
  FirstTty tty;
  std::atomic<bool> stop{false};
  devices::PanTiltEmulatorSettings e;
  e.speed = 20.0;
  e.resetSeconds = 0.3;
  e.stop = [&] { return stop.load(); };
  e.ready = tty.ready();
  std::thread emulator([&] { (void)devices::runPanTiltEmulator(*survey, e); });
  const std::string path = tty.wait();
  const Killed k =
      path.empty() ? Killed{"", "the emulator opened no pty"}
                   : killAfter("--pantilt " + path + " --pantilt-reset 0.8 --duration 60", 5.0, dir);
  stop = true;
  emulator.join();
  ASSERT_TRUE(k.killed) << k.failure;

  const std::string fixed = dir + "/fixed.bag";
  std::string out;
  ASSERT_EQ(runCommand(std::string(TRAVERSE_EXE) + " bag reindex " + k.bag + " --out " + fixed, &out), 0)
      << out;
  const auto pyStations = countWithPythonRosbag(fixed, "/pantilt/points", dir);
  const auto pyPackets = countWithPythonRosbag(fixed, "/odometry_packets", dir);
  auto recorded = devices::loadPanTiltSession(fixed);
  ASSERT_TRUE(recorded.ok()) << recorded.error().message;
  EXPECT_EQ(pyStations.messages, recorded->stations.size());
  EXPECT_EQ(pyPackets.messages, recorded->packets.size());
  EXPECT_GE(pyStations.events, 1u);
  // Measured 2 stations and 6 packets 5 s in (the 0.3 s boot, the line-bound raster's lag).
  ASSERT_GE(recorded->stations.size(), 1u);
  ASSERT_GE(recorded->packets.size(), 3u);
  ASSERT_LE(recorded->stations.size(), survey->stations.size());
  for (std::size_t i = 0; i < recorded->stations.size(); ++i) {  // a prefix, each whole
    EXPECT_EQ(recorded->stations[i].index, survey->stations[i].index) << "station " << i;
    EXPECT_EQ(recorded->stations[i].cloud.size(), survey->stations[i].cloud.size()) << "station " << i;
  }
  ASSERT_LE(recorded->packets.size(), survey->packets.size());
  for (std::size_t i = 0; i < recorded->packets.size(); ++i) {
    EXPECT_EQ(recorded->packets[i].odometry.text(), survey->packets[i].odometry.text()) << "packet " << i;
  }
  // The pan-tilt's messages are sparse (a station every ~0.9 s here, none while it scans),
  // so "every message older than 1 s before the kill" is checked on the survey's clock: the
  // first message missing was due (survey time / speed after the last one recorded; the
  // line's lag only delays it) less than 1 s before the kill.
  const auto& lastStation = recorded->stations.back();
  const bool stationLast =
      recorded->packets.empty() || lastStation.end >= recorded->packets.back().time;
  const double lastArrival = stationLast ? lastStation.end : recorded->packets.back().time;
  const double lastSurvey = stationLast ? survey->stations[recorded->stations.size() - 1].end
                                        : survey->packets[recorded->packets.size() - 1].time;
  double nextSurvey = 1e300;
  if (recorded->stations.size() < survey->stations.size())
    nextSurvey = survey->stations[recorded->stations.size()].end;
  if (recorded->packets.size() < survey->packets.size())
    nextSurvey = std::min(nextSurvey, survey->packets[recorded->packets.size()].time);
  const double nextDue = lastArrival + (nextSurvey - lastSurvey) / e.speed;
  EXPECT_DOUBLE_EQ(std::max(pyStations.last, pyPackets.last), lastArrival);
  std::cout << "killed " << recorded->stations.size() << " stations and " << recorded->packets.size()
            << " odometry packets in; python3-rosbag reads " << pyStations.messages << " stations, "
            << pyPackets.messages << " packets and " << pyStations.events
            << " events; the last message arrived " << k.at - lastArrival
            << " s before the kill, the first missing one was due " << k.at - nextDue
            << " s before it\n";
  EXPECT_GE(k.at - lastArrival, 0.0);
  EXPECT_LT(k.at - nextDue, 1.0);
}
}  // namespace
}  // namespace traverse::test
