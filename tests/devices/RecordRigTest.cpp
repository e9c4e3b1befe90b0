// `traverse record --rig rig.json`: the devices of the rig file's "devices" object (what the
// Acquire dock's Save Rig writes), on the real binary. The real VLP-16 capture replayed to
// the port the rig file names is recorded; a rig file without devices is one sentence.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "Loopback.hpp"
#include "TestData.hpp"
#include "devices/RigFile.hpp"
#include "devices/Udp.hpp"

namespace traverse::test {
namespace {

namespace fs = std::filesystem;

TEST(RecordRig, TheRigFilesDevicesAreRecorded) {
  auto source = devices::loadVlp16Recording(realData("velodyne/vlp16_gps_mrpt.pcap"));
  ASSERT_TRUE(source.ok()) << source.error().message;
  std::uint16_t port = 0;
  {
    auto probe = devices::UdpReceiver::bind({"127.0.0.1", 0});
    ASSERT_TRUE(probe.ok());
    port = probe->port();
  }
  const std::string dir = scratchDir();
  devices::RecorderSettings rig;
  rig.vlp16 = devices::Endpoint{"127.0.0.1", port};
  rig.vlp16PositionPort = -1;
  ASSERT_TRUE(devices::writeRigDevices(dir + "/rig.json", rig).ok());
  const std::string bag = dir + "/rig.bag";
  std::string out;
  std::thread recorder([&] {
    (void)runCommand(std::string(TRAVERSE_EXE) + " record --rig " + dir + "/rig.json --out " + bag +
                         " --duration 3",
                     &out);
  });
  for (int i = 0; i < 200 && !fs::exists(bag); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  devices::Vlp16EmulatorSettings e;
  e.data = {"127.0.0.1", port};
  e.positionPort = -1;
  auto sent = devices::runVlp16Emulator(*source, e);
  recorder.join();
  ASSERT_TRUE(sent.ok()) << sent.error().message;
  const auto scans = readScans(bag);
  std::size_t packets = 0;
  for (const auto& s : scans) packets += s.scan.packets.size();
  std::cout << out << "rig file: " << scans.size() << " scans, " << packets << " of "
            << sent->dataPackets << " data packets recorded\n";
  EXPECT_NE(out.find("vlp16 on 127.0.0.1:" + std::to_string(port) + " (position port -1)"),
            std::string::npos)
      << out;
  // The capture's 293 data packets, every one (measured: in 5 scans).
  EXPECT_GE(scans.size(), 3u);
  EXPECT_EQ(packets, sent->dataPackets);
}

TEST(RecordRig, ARigFileWithoutDevicesIsOneSentence) {
  const std::string dir = scratchDir();
  std::ofstream(dir + "/rig.json") << R"({"rig": "rover-2d", "frames": []})";
  std::string out;
  const int rc = runCommand(std::string(TRAVERSE_EXE) + " record --rig " + dir +
                                "/rig.json --out " + dir + "/never.bag --duration 1",
                            &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_EQ(out,
            "traverse record: " + dir + "/rig.json names no devices (no \"devices\" object)\n");
  EXPECT_FALSE(fs::exists(dir + "/never.bag"));
}

}  // namespace
}  // namespace traverse::test
