// The emulators' repeat (`traverse emulate vlp16|hokuyo --loop`, the window's emulated rig):
// the bundled real VLP-16 capture (293 data packets, ~0.4 s) sent for 2.5 s over 127.0.0.1 is
// recorded whole, its revolutions' stamps rising across the repeats and no clock resync.
#include <gtest/gtest.h>

#include <iostream>

#include "Loopback.hpp"
#include "TestData.hpp"

namespace traverse::test {
namespace {

TEST(EmulatorLoop, ARepeatedCaptureIsRecordedWholeWithItsClockRunningOn) {
  auto source = devices::loadVlp16Recording(realData("velodyne/vlp16_gps_mrpt.pcap"));
  ASSERT_TRUE(source.ok()) << source.error().message;
  devices::Vlp16EmulatorSettings e;
  e.repeat = true;
  e.duration = 2.5;
  const std::string bag = scratchDir() + "/looped.bag";
  const auto run = recordOverLoopback(*source, e, bag, false);
  const auto scans = readScans(bag);
  std::size_t packets = 0;
  double widest = 0.0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    packets += scans[i].scan.packets.size();
    for (std::size_t p = 1; p < scans[i].scan.packets.size(); ++p) {
      widest = std::max(widest, scans[i].scan.packets[p].stamp.toSec() -
                                    scans[i].scan.packets[p - 1].stamp.toSec());
    }
    if (i > 0) {
      const double step = scans[i].scan.packets.front().stamp.toSec() -
                          scans[i - 1].scan.packets.back().stamp.toSec();
      EXPECT_GT(step, 0.0) << "scan " << i;
      widest = std::max(widest, step);
    }
  }
  std::cout << "looped: " << run.sent.dataPackets << " packets sent, " << packets << " in "
            << scans.size() << " scans recorded, " << run.recorded.clockResyncs
            << " clock resyncs, widest packet step " << widest << " s\n";
  // 754 packets a second for 2.5 s: ~1,885, six plays of the capture.
  EXPECT_GT(run.sent.dataPackets, 5 * 293u);
  EXPECT_EQ(packets, run.sent.dataPackets);
  EXPECT_EQ(run.recorded.clockResyncs, 0u);
  EXPECT_LT(widest, 0.01);  // 1.33 ms apart; a repeat no wider than a few packets
}

}  // namespace
}  // namespace traverse::test
