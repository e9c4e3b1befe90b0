// Issue 12: the VLP-16 emulator and `traverse record`'s recorder against each other over
// 127.0.0.1 at real rate. A simulated walk and the real captures are recorded packet for
// packet; a misbehaving device (silent 5 s, garbage, broken packets) is reported and the
// gap recorded with its start and end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "Loopback.hpp"
#include "SessionImu.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "core/Trajectory.hpp"
#include "devices/Vlp16Scans.hpp"
#include "io/bag/BagReader.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/RosSerialization.hpp"
#include "io/recording/Recording.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"

namespace traverse::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<ScanMessage> expectAllRecorded(const std::string& source, const std::string& bag,
                                           const LoopbackRun& run) {
  EXPECT_EQ(run.recorded.kernelDrops, 0u);
  EXPECT_EQ(run.recorded.queueDrops, 0u);
  EXPECT_EQ(run.recorded.badPackets, 0u);
  EXPECT_EQ(run.recorded.dataPackets, run.sent.dataPackets);
  // No gap but the silence after the last packet (the recording runs on 1.5 s).
  EXPECT_LE(run.recorded.gaps.size(), 1u);
  for (const auto& g : run.recorded.gaps) EXPECT_EQ(g.end, 0.0);
  return readScans(bag);
}

struct SlamRun {
  slam::AteResult ate;
  Trajectory trajectory;
  bool lostTrack = false;
};

// `from`: the first sweep stamp to process [s] (0: the whole recording).
SlamRun slamAte(const std::string& bag, const std::string& out, const Trajectory& truth,
                double from, bool imu) {
  slam::SlamConfig c;
  c.bagPath = bag;
  c.useImu = imu;
  if (from > 0) {
    auto reader = BagReader::open(bag);
    EXPECT_TRUE(reader.ok());
    if (!reader.ok()) return {};
    c.intervals = {{from - reader->info().start.toSec(), 1e6}};
  }
  c.topic = "/velodyne_packets";
  c.removeReflections = false;
  auto r = slam::runSlam(c, out);
  EXPECT_TRUE(r.ok()) << r.error().message;
  if (!r.ok()) return {};
  auto ate = slam::absoluteTrajectoryError(r->trajectory, truth);
  EXPECT_TRUE(ate.ok());
  return {ate.ok() ? *ate : slam::AteResult{}, r->trajectory, r->report.lostTrack};
}

Trajectory shifted(const Trajectory& t, double dt) {
  auto poses = t.poses();
  for (auto& p : poses) p.time += dt;
  return Trajectory(poses);
}

TEST(RecordVlp16, SimulatedWalkOverLoopbackRecordsEveryPacketAndSlamsTheSame) {
  const std::string session = corridorPacketSession();
  const std::string dir = scratchDir();
  auto source = devices::loadVlp16Recording(session + "/recording.bag");
  ASSERT_TRUE(source.ok()) << source.error().message;
  const auto run = recordOverLoopback(*source, {}, dir + "/live.bag", false);
  const auto simulated = readScans(session + "/recording.bag");
  const auto live = expectAllRecorded(session, dir + "/live.bag", run);
  EXPECT_EQ(run.sent.dataPackets, source->size());
  std::cout << "sent " << run.sent.dataPackets << " packets in " << run.sent.seconds
            << " s (latest " << run.sent.worstLateness * 1e3 << " ms late), recorded "
            << run.recorded.dataPackets << " in " << live.size() << " scans; kernel drops "
            << run.recorded.kernelDrops << ", queue drops " << run.recorded.queueDrops
            << ", queue high water " << run.recorded.queueHighWater << ", receive buffer "
            << run.recorded.receiveBuffer << " B\n";

  // The same scans as the simulator wrote, packet for packet and byte for byte; the stamps
  // are the simulator's moved by one constant (the host clock's offset), give or take the
  // least loopback delay the clock mapping has seen so far.
  ASSERT_EQ(live.size(), simulated.size());
  const double offset = live[0].scan.packets[0].stamp.toSec() -
                        simulated[0].scan.packets[0].stamp.toSec();
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < live.size(); ++i) {
    const auto &a = live[i].scan, &b = simulated[i].scan;
    ASSERT_EQ(a.packets.size(), b.packets.size()) << "scan " << i;
    EXPECT_EQ(a.header.seq, i);
    EXPECT_EQ(a.header.frameId, b.header.frameId);
    for (std::size_t p = 0; p < a.packets.size(); ++p) {
      ASSERT_TRUE(a.packets[p].data == b.packets[p].data) << "scan " << i << " packet " << p;
      const double d = a.packets[p].stamp.toSec() - b.packets[p].stamp.toSec() - offset;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    EXPECT_EQ(a.header.stamp, a.packets.back().stamp);
  }
  std::cout << "stamps = simulator's + " << offset << " s, spread " << (hi - lo) * 1e6
            << " us\n";
  // 1 ms: at 1.4 m/s a stamp off by that much moves a pose by 1.4 mm; the spread measured
  // here is tens of microseconds (the loopback delay's jitter floor).
  EXPECT_LE(hi - lo, 1e-3);

  // The SLAM of the recording equals the SLAM of the simulator's own bag, on the same
  // sweeps: the simulator's bag starts with its first IMU message, 5 ms after the first
  // sweep's stamp, so its SLAM leaves that sweep out; the recording's is given the same
  // first sweep. The recorder drives no IMU yet, so the session's IMU is added to the
  // recording, moved onto the host clock by the offset measured above.
  auto truth = readTum(session + "/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok());
  auto simBag = BagReader::open(session + "/recording.bag");
  ASSERT_TRUE(simBag.ok());
  std::size_t first = 0;
  while (first < simulated.size() &&
         simulated[first].scan.packets[0].stamp.toSec() < simBag->info().start.toSec()) {
    ++first;
  }
  ASSERT_LT(first, live.size());
  const double liveFrom = live[first].scan.packets[0].stamp.toSec() - 0.01;  // a tenth of a sweep
  const std::string merged = dir + "/live-imu.bag";
  const auto added = addSessionImu(dir + "/live.bag", session + "/recording.bag", offset, merged);
  ASSERT_TRUE(added.ok()) << added.error().message;
  const auto a = slamAte(session + "/recording.bag", dir + "/slam-sim", *truth, 0.0, true);
  const auto b = slamAte(merged, dir + "/slam-live", shifted(*truth, offset), liveFrom, true);
  double worst = 0;
  const auto& pa = a.trajectory.poses();
  const auto& pb = b.trajectory.poses();
  ASSERT_EQ(pb.size(), pa.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_NEAR(pb[i].time - offset, pa[i].time, 1e-3);
    worst = std::max(worst, (pb[i].translation - pa[i].translation).norm());
  }
  std::cout << "SLAM of " << pa.size() << " sweeps (first " << first << " left out as the "
            << "simulator's bag's SLAM does): ATE RMSE " << a.ate.rmse * 1e3
            << " mm on the simulator's bag, " << b.ate.rmse * 1e3 << " mm on the recording; "
            << "poses at most " << worst * 1e3 << " mm apart; lost track " << a.lostTrack
            << " / " << b.lostTrack << "\n";
  EXPECT_GT(a.ate.pairs, 150u);
  EXPECT_FALSE(a.lostTrack);
  EXPECT_FALSE(b.lostTrack);
  EXPECT_LE(std::abs(a.ate.rmse - b.ate.rmse), 0.001);
  EXPECT_LE(b.ate.rmse, 0.05);
}

// The real VLP-16 captures (ports and pacing as captured): every data packet recorded byte
// for byte, in order, and every position packet received.
TEST(RecordVlp16, RealCapturesReplayedOverLoopbackAreRecordedByteIdentical) {
  const std::string dir = scratchDir();
  for (const std::string name : {"vlp16_gps_mrpt.pcap", "vlp16_pid0x21_rlu.pcap"}) {
    SCOPED_TRACE(name);
    auto source = devices::loadVlp16Recording(realData("velodyne/" + name));
    ASSERT_TRUE(source.ok()) << source.error().message;
    std::vector<const devices::EmulatedDatagram*> data;
    std::size_t positions = 0;
    for (const auto& d : *source) {
      if (d.position) {
        ++positions;
      } else {
        data.push_back(&d);
      }
    }
    const std::string bag = dir + "/" + name + ".bag";
    const auto run = recordOverLoopback(*source, {}, bag, true);
    const auto scans = expectAllRecorded(realData("velodyne/" + name), bag, run);
    EXPECT_EQ(run.recorded.positionPackets, positions);
    std::size_t k = 0;
    for (const auto& s : scans) {
      for (const auto& p : s.scan.packets) {
        ASSERT_LT(k, data.size());
        ASSERT_TRUE(std::equal(p.data.begin(), p.data.end(), data[k]->bytes.begin()))
            << "packet " << k;
        ++k;
      }
    }
    EXPECT_EQ(k, data.size());
    std::cout << name << ": " << k << " data packets in " << scans.size() << " scans and "
              << positions << " position packets recorded\n";
    if (positions > 0) {  // the GPS capture's PPS state is in the events
      const auto events = readEvents(bag);
      EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const std::string& e) {
        return json::parse(e)["event"] == "pps";
      }));
    }
  }
}

// Recorded to an MCAP file (journalled to a bag while it runs): the same packets, byte for
// byte, read back through the recording reader; the events topic carried; the journal gone.
TEST(RecordVlp16, ARecordingToMcapHoldsEveryPacketAndEvent) {
  const std::string dir = scratchDir();
  const std::string name = "vlp16_gps_mrpt.pcap";
  auto source = devices::loadVlp16Recording(realData("velodyne/" + name));
  ASSERT_TRUE(source.ok()) << source.error().message;
  std::vector<const devices::EmulatedDatagram*> data;
  for (const auto& d : *source) {
    if (!d.position) data.push_back(&d);
  }
  const std::string out = dir + "/session.mcap";
  const auto run = recordOverLoopback(*source, {}, out, true);
  EXPECT_EQ(run.recorded.dataPackets, data.size());
  EXPECT_FALSE(fs::exists(out + ".bag")) << "the journal is removed after a clean stop";
  auto rec = Recording::open(out);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  EXPECT_EQ((*rec)->info().kind, RecordingKind::Mcap);
  ASSERT_NE((*rec)->topic("/traverse/events"), nullptr);
  EXPECT_EQ((*rec)->topic("/traverse/events")->messages, run.recorded.events);
  std::size_t k = 0;
  const Status read = (*rec)->read({"/velodyne_packets"}, [&](const RecordingMessage& m) -> Status {
    auto scan = decodeVelodyneScan(m);
    if (!scan) return scan.error();
    for (const auto& p : scan->packets) {
      if (k >= data.size() || !std::equal(p.data.begin(), p.data.end(), data[k]->bytes.begin())) {
        return Error::format("packet " + std::to_string(k) + " differs");
      }
      ++k;
    }
    return {};
  });
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(k, data.size());
  std::cout << name << " to MCAP: " << k << " data packets and " << run.recorded.events
            << " events\n";
}

// Silent for 5 s mid-session, with garbage datagrams and broken packets around it: the
// silence is reported within 2 s, the gap recorded with its start and end, packets
// recorded again when they return, and only the bad datagrams left out.
TEST(RecordVlp16, SilenceGarbageAndBadPacketsAreReportedAndTheRestRecorded) {
  const std::string session = corridorPacketSession();
  const std::string dir = scratchDir();
  auto source = devices::loadVlp16Recording(session + "/recording.bag");
  ASSERT_TRUE(source.ok()) << source.error().message;
  devices::Vlp16EmulatorSettings e;
  e.duration = 12.0;
  e.silentAt = 4.0;
  e.silentFor = 5.0;
  e.garbageEvery = 500;
  e.badEvery = 700;
  const auto run = recordOverLoopback(*source, e, dir + "/faulty.bag", false);
  std::cout << "sent " << run.sent.dataPackets << ", held back " << run.sent.silenced
            << ", garbage " << run.sent.garbage << ", broken " << run.sent.bad << "; recorded "
            << run.recorded.dataPackets << ", bad " << run.recorded.badPackets << "\n";
  EXPECT_GT(run.sent.silenced, 3000u);  // 5 s at 754 packets/s
  EXPECT_GT(run.sent.garbage, 0u);
  EXPECT_GT(run.sent.bad, 0u);
  EXPECT_EQ(run.recorded.dataPackets, run.sent.dataPackets);
  EXPECT_EQ(run.recorded.badPackets, run.sent.garbage + run.sent.bad);
  EXPECT_EQ(run.recorded.kernelDrops + run.recorded.queueDrops, 0u);

  // The 5 s gap, then the silence after the last packet (the recording runs on 1.5 s).
  ASSERT_EQ(run.recorded.gaps.size(), 2u);
  EXPECT_EQ(run.recorded.gaps[1].end, 0.0);
  const auto gap = run.recorded.gaps[0];
  EXPECT_NEAR(gap.end - gap.start, 5.0, 0.1);  // a packet spacing and the host's scheduling

  const auto events = firstGapEvents(dir + "/faulty.bag");
  const double silentAt = events.silentFrom, detectedAt = events.detectedAt;
  const double start = events.reconnectedFrom, end = events.reconnectedAt;
  std::size_t bad = 0;
  for (const auto& text : readEvents(dir + "/faulty.bag")) {
    const auto ev = json::parse(text);
    if (ev["event"] == "bad_packets") bad += ev["count"].get<std::size_t>();
  }
  std::cout << "silence reported " << detectedAt - silentAt << " s after the last packet; gap "
            << end - start << " s\n";
  EXPECT_GT(silentAt, 0.0);
  EXPECT_LE(detectedAt - silentAt, 2.0);
  EXPECT_GE(detectedAt - silentAt, 1.0);  // not before the 1 s of silence
  EXPECT_EQ(start, silentAt);
  EXPECT_DOUBLE_EQ(end, gap.end);
  EXPECT_EQ(bad, run.recorded.badPackets);
  EXPECT_TRUE(std::any_of(run.warnings.begin(), run.warnings.end(), [](const std::string& w) {
    return w.find("no data since") != std::string::npos;
  }));
}

}  // namespace
}  // namespace traverse::test

namespace traverse::test {
namespace {

// The disk "nearly full" (a limit above the disk's free space): the recording stops by
// itself within its first second of checks, says why, and leaves a complete, indexed bag
// whose events end with disk_low and recording_stopped.
TEST(RecordVlp16, StopsCleanlyBeforeTheDiskIsFull) {
  const std::string dir = scratchDir();
  devices::RecorderSettings rs;
  rs.out = dir + "/full.bag";
  rs.vlp16 = devices::Endpoint{"127.0.0.1", 0};
  rs.vlp16PositionPort = -1;
  rs.duration = 30.0;
  rs.minFreeBytes = ~0ull >> 1;  // more than any disk holds
  std::vector<std::string> warnings;
  Progress progress([](double, const std::string&) {},
                    [&](const std::string& m) { warnings.push_back(m); });
  auto recorder = devices::Recorder::open(rs);
  ASSERT_TRUE(recorder.ok()) << recorder.error().message;
  auto report = (*recorder)->run(progress);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_TRUE(report->stoppedForDisk);
  EXPECT_LT(report->seconds, 5.0);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings.back().find("MiB left on the disk"), std::string::npos) << warnings.back();
  auto bag = BagReader::open(rs.out);
  ASSERT_TRUE(bag.ok());
  EXPECT_TRUE(bag->info().indexed);
  const auto events = readEvents(rs.out);
  ASSERT_GE(events.size(), 3u);
  EXPECT_NE(events[events.size() - 2].find("\"disk_low\""), std::string::npos);
  EXPECT_NE(events.back().find("\"recording_stopped\""), std::string::npos);
}

}  // namespace
}  // namespace traverse::test
