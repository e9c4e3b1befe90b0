// Issue 12: `kill -9` of the real `traverse record` binary mid-session. After `traverse bag
// reindex` the bag opens in python3-rosbag and holds every message older than 1 s before
// the kill: for the VLP-16 the recorded scans are an unbroken prefix of what the emulator
// sent, byte for byte; for a serial device (the RPLidar on a pseudo-terminal) and the
// Hokuyo over TCP no scan is missing between the first and the last; for each the last
// arrived less than 1 s before the kill.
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
  const std::string bag = dir + "/killed.bag";
  const std::string exe = TRAVERSE_EXE;
  const pid_t pid = startRecorder(
      "--vlp16 127.0.0.1:" + std::to_string(port) + " --vlp16-position-port -1 --duration 60", bag, dir);
  ASSERT_GT(pid, 0);

  std::atomic<bool> stop{false};
  devices::Vlp16EmulatorSettings e;
  e.data = {"127.0.0.1", port};
  e.positionPort = -1;
  e.stop = [&] { return stop.load(); };
  std::thread sender([&] { (void)devices::runVlp16Emulator(*source, e); });
  std::this_thread::sleep_for(std::chrono::seconds(7));  // 7 s into the 20 s session
  const double killedAt = wallNow();
  const bool killed = killNine(pid);
  stop = true;
  sender.join();
  ASSERT_TRUE(killed);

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

  std::mutex m;
  std::string tty;
  std::atomic<bool> stop{false};
  devices::RplidarEmulatorSettings e;
  e.stop = [&] { return stop.load(); };
  e.ready = [&](const std::string& path) {
    std::lock_guard<std::mutex> lock(m);
    if (tty.empty()) tty = path;
  };
  std::thread emulator([&] { (void)devices::runRplidarEmulator(*scans, e); });
  auto ttyPath = [&] {
    std::lock_guard<std::mutex> lock(m);
    return tty;
  };
  for (int i = 0; i < 200 && ttyPath().empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const std::string bag = dir + "/killed.bag";
  const pid_t pid = ttyPath().empty() ? 0 : startRecorder("--rplidar " + ttyPath() + " --duration 60", bag, dir);
  if (pid > 0) std::this_thread::sleep_for(std::chrono::seconds(6));
  const double killedAt = wallNow();
  const bool killed = pid > 0 && killNine(pid);
  stop = true;
  emulator.join();
  ASSERT_GT(pid, 0) << "the emulator opened no pty, or traverse record did not start";
  ASSERT_TRUE(killed);

  expectLaserScansUpToTheKill(bag, "/scan_horizontal", *scans, killedAt, 15, dir);  // ~6 s at 5.5 Hz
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
  const std::string bag = dir + "/killed.bag";
  const pid_t pid =
      port < 0 ? 0 : startRecorder("--hokuyo 127.0.0.1:" + std::to_string(port.load()) + " --duration 60", bag, dir);
  if (pid > 0) std::this_thread::sleep_for(std::chrono::seconds(5));
  const double killedAt = wallNow();
  const bool killed = pid > 0 && killNine(pid);
  stop = true;
  emulator.join();
  ASSERT_GT(pid, 0) << "the emulator did not listen, or traverse record did not start";
  ASSERT_TRUE(killed);
  expectLaserScansUpToTheKill(bag, "/scan", *scans, killedAt, 100, dir);  // ~5 s at 40 Hz
}
}  // namespace
}  // namespace traverse::test
