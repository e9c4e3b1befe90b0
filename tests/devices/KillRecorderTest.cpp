// Issue 12: `kill -9` of the real `traverse record` binary mid-session. After `traverse bag
// reindex` the bag opens in python3-rosbag and holds every message older than 1 s before
// the kill: the recorded scans are an unbroken prefix of what the emulator sent, byte for
// byte, and the last of them arrived less than 1 s before the kill.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "Loopback.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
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
  ASSERT_EQ(runCommand(exe + " record --out " + bag + " --vlp16 127.0.0.1:" + std::to_string(port) +
                       " --vlp16-position-port -1 --duration 60 > " + dir + "/record.log 2>&1 & echo $! > " +
                       dir + "/pid"),
            0);
  pid_t pid = 0;
  std::ifstream(dir + "/pid") >> pid;
  ASSERT_GT(pid, 0);
  for (int i = 0; i < 200 && !fs::exists(bag); ++i) {  // the sockets are bound before the bag
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(fs::exists(bag));

  std::atomic<bool> stop{false};
  devices::Vlp16EmulatorSettings e;
  e.data = {"127.0.0.1", port};
  e.positionPort = -1;
  e.stop = [&] { return stop.load(); };
  std::thread sender([&] { (void)devices::runVlp16Emulator(*source, e); });
  std::this_thread::sleep_for(std::chrono::seconds(7));  // 7 s into the 20 s session
  const double killedAt = wallNow();
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  stop = true;
  sender.join();
  for (int i = 0; i < 100 && alive(pid); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(alive(pid));

  const std::string fixed = dir + "/fixed.bag";
  std::string out;
  ASSERT_EQ(runCommand(exe + " bag reindex " + bag + " --out " + fixed, &out), 0) << out;

  // python3-rosbag opens the repaired bag and counts what it holds.
  const std::string script =
      "import rosbag, sys\n"
      "b = rosbag.Bag(sys.argv[1])\n"
      "n = 0; last = 0; ev = 0\n"
      "for topic, m, t in b.read_messages():\n"
      "    if topic == '/velodyne_packets':\n"
      "        n += 1; last = t.to_sec(); assert len(m.packets) > 0\n"
      "    elif topic == '/traverse/events': ev += 1\n"
      "print(n, repr(last), ev)\n";
  std::ofstream(dir + "/count.py") << script;
  const std::string counted = commandOutput("/usr/bin/python3 " + dir + "/count.py " + fixed);
  std::size_t pyScans = 0, pyEvents = 0;
  double pyLast = 0;
  std::istringstream(counted) >> pyScans >> pyLast >> pyEvents;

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

}  // namespace
}  // namespace traverse::test
