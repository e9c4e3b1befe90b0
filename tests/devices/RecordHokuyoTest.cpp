// Issue 12: the Hokuyo UTM-30LX (SCIP 2.0 over TCP) through its emulator and the recorder
// on 127.0.0.1: the recorded LaserScans are the simulated ones within the protocol's 1 mm,
// a scan with a bad checksum is counted and dropped, and a 2 s silence is a gap with its
// start and end.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

#include "Loopback.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "devices/HokuyoEmulator.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::test {
namespace {

// Every range within the protocol's 1 mm (half of it after rounding), or no return on both.
bool sameScan(const msg::LaserScan& a, const msg::LaserScan& b) {
  if (a.ranges.size() != b.ranges.size()) return false;
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    const bool noneA = devices::scipRange(a.ranges[i], a.rangeMin, a.rangeMax) < 23;
    const bool noneB = !std::isfinite(b.ranges[i]);
    if (noneA != noneB) return false;
    if (!noneA && std::abs(a.ranges[i] - b.ranges[i]) > 0.0005f + 1e-5f) return false;  // + float rounding
  }
  return true;
}

// The simulated front scanner of an 8 s seminar-epochs walk (hokuyo-3), served by the SCIP
// emulator with `e`'s faults on an ephemeral 127.0.0.1 port and recorded into `bagPath`; the
// recorder stops 0.5 s after the emulator finishes (60 s at the most).
struct EmulatedRun {
  std::vector<msg::LaserScan> source;  // the scans the emulator was given
  devices::HokuyoEmulatorReport sent;
  Result<devices::RecordReport> report = Error::invalid("not run");
};

EmulatedRun recordEmulatedHokuyo(devices::HokuyoEmulatorSettings e, const std::string& bagPath) {
  EmulatedRun run;
  const std::string session = hokuyoSeminarSession();
  auto source = devices::loadLaserScans(session + "/recording.bag", "/scan_front");
  EXPECT_TRUE(source.ok()) << source.error().message;
  if (!source.ok()) return run;
  run.source = std::move(*source);
  std::atomic<int> port{-1};
  std::atomic<bool> done{false};
  e.at = {"127.0.0.1", 0};
  e.ready = [&](std::uint16_t p) { port = p; };
  std::thread emulator([&] {
    auto r = devices::runHokuyoEmulator(run.source, e);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (r.ok()) run.sent = *r;
    done = true;
  });
  for (int i = 0; i < 200 && port < 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  devices::RecorderSettings rs;
  rs.out = bagPath;
  rs.hokuyo = devices::Endpoint{"127.0.0.1", static_cast<std::uint16_t>(std::max(0, port.load()))};
  const auto started = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point doneAt{};
  rs.stopRequested = [&] {
    const auto now = std::chrono::steady_clock::now();
    if (done && doneAt == std::chrono::steady_clock::time_point{}) doneAt = now;
    return (done && now - doneAt > std::chrono::milliseconds(500)) ||
           now - started > std::chrono::seconds(60);
  };
  auto recorder = devices::Recorder::open(rs);
  if (port < 0) {
    ADD_FAILURE() << "the emulator did not start listening within 2 s";
  } else if (!recorder.ok()) {
    run.report = recorder.error();
  } else {
    run.report = (*recorder)->run();
  }
  emulator.join();
  return run;
}

TEST(RecordHokuyo, ScansOverScipMatchTheSimulationAndFaultsAreRecorded) {
  const std::string bag = scratchDir() + "/hokuyo.bag";
  devices::HokuyoEmulatorSettings e;
  e.badChecksumEvery = 40;
  e.silentAt = 3.0;
  e.silentFor = 2.0;
  auto run = recordEmulatedHokuyo(e, bag);
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& sent = run.sent;
  const auto& report = run.report;
  const auto* source = &run.source;

  const auto recorded = readLaserScans(bag, "/scan");
  std::cout << "emulator sent " << sent.scansSent << " scans (" << sent.badChecksums
            << " with a bad checksum, " << sent.silenced << " held back while silent); recorded "
            << recorded.size() << ", checksum errors " << report->hokuyoChecksumErrors << "\n";
  EXPECT_GT(sent.scansSent, 200u);  // 8 s at 40 Hz less the silence and the connection
  EXPECT_GT(sent.badChecksums, 3u);
  EXPECT_EQ(report->hokuyoChecksumErrors, sent.badChecksums);
  EXPECT_EQ(recorded.size(), sent.scansSent - sent.badChecksums);
  EXPECT_EQ(report->hokuyoScans, recorded.size());
  EXPECT_EQ(report->queueDrops, 0u);

  // Each recorded scan is the next simulated one (skipping those not sent), ranges within
  // 1 mm, the UTM-30LX's angles, and stamps spaced as the simulation's within the ms clock.
  std::size_t j = 0, matched = 0, first = 0;
  double worstStamp = 0;
  const double angle = 0.25 * M_PI / 180;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    while (j < source->size() && !sameScan((*source)[j], recorded[i])) ++j;
    ASSERT_LT(j, source->size()) << "recorded scan " << i << " is none of the simulation's";
    ++matched;
    EXPECT_NEAR(recorded[i].angleMin, -135 * M_PI / 180, 1e-5);
    EXPECT_NEAR(recorded[i].angleIncrement, angle, 1e-7);
    if (i == 0) first = j;
    const double dr = recorded[i].header.stamp.toSec() - recorded[0].header.stamp.toSec();
    const double ds = (*source)[j].header.stamp.toSec() - (*source)[first].header.stamp.toSec();
    worstStamp = std::max(worstStamp, std::abs(dr - ds));
    ++j;
  }
  EXPECT_EQ(matched, recorded.size());
  std::cout << "every recorded scan matches a simulated one within 1 mm; stamps within "
            << worstStamp * 1e3 << " ms of the simulation's spacing\n";
  EXPECT_LE(worstStamp, 0.0015);  // the sensor's 1 ms clock, rounded twice

  ASSERT_GE(report->gaps.size(), 1u);
  const auto gap = report->gaps[0];
  EXPECT_EQ(gap.device, "hokuyo");
  std::cout << "gap " << gap.end - gap.start << " s\n";
  EXPECT_NEAR(gap.end - gap.start, 2.025, 0.1);  // the silence and one 25 ms scan period
  const double detected = firstGapEvents(bag).detectedAt;
  ASSERT_GT(detected, 0.0);
  std::cout << "silence reported " << detected - gap.start << " s after the last scan\n";
  EXPECT_LE(detected - gap.start, 2.0);
  EXPECT_GE(detected - gap.start, 1.0);
}

}  // namespace
}  // namespace traverse::test

namespace traverse::test {
namespace {

// Unplugged: the emulator closes the link 2 s in and hangs up on every connection for 2 s.
// The driver reconnects (a new TCP session, TM sync again) within 2 s of the sensor coming
// back, and the gap is recorded with its start and end.
TEST(RecordHokuyo, AClosedLinkIsReconnectedAndTheGapRecorded) {
  const std::string bag = scratchDir() + "/unplugged.bag";
  devices::HokuyoEmulatorSettings e;
  e.duration = 6.0;
  e.closeAt = 2.0;
  e.closeFor = 2.0;
  auto run = recordEmulatedHokuyo(e, bag);
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& sent = run.sent;
  const auto& report = run.report;
  std::cout << "emulator: " << sent.clients << " sessions, " << sent.refused
            << " connections hung up on, " << sent.scansSent << " scans; recorder: "
            << report->hokuyoConnections << " connections, " << report->hokuyoScans << " scans\n";
  EXPECT_GE(sent.clients, 2u);
  EXPECT_EQ(report->hokuyoScans, sent.scansSent);
  EXPECT_GE(report->hokuyoConnections, 2u);
  ASSERT_GE(report->gaps.size(), 1u);
  const auto gap = report->gaps[0];
  ASSERT_GT(gap.end, 0.0);
  std::cout << "gap " << gap.end - gap.start << " s for a 2 s unplug\n";
  EXPECT_GE(gap.end - gap.start, 2.0);
  EXPECT_LE(gap.end - gap.start, 2.0 + 2.0);  // back within 2 s of the sensor's return
  bool reconnected = false;
  for (const auto& text : readEvents(bag)) {
    reconnected = reconnected || text.find("\"reconnected\"") != std::string::npos;
  }
  EXPECT_TRUE(reconnected);
}

}  // namespace
}  // namespace traverse::test
