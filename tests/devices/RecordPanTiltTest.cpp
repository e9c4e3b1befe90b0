// Issue 12: seed 001's pan-tilt LiDAR-Lite scanner (an Arduino at 9600 8N1, the line protocol
// of sensors/PanTilt.hpp) through its emulator on a pseudo-terminal, the driver and the
// recorder: the stations and odometry packets of a simulated static-pantilt survey of
// flat-4-rooms recorded as /pantilt/points and /odometry_packets in the simulator's own form,
// and the static-pantilt SLAM on the recording against the SLAM on the simulator's bag; a
// stretch at the true baud rate; garbage and bad checksums; a silence; an unplug.
// 9600 baud is 960 bytes/s, about 40 points/s: one 5-degree station (up to 703 points) takes
// ~18 s and the survey's 11 stations over 3 minutes, so the survey tests run the emulator at
// 20 times the session's clock and the line's pace (SPEED below: 192,000 baud equivalent,
// the same ratio of line to raster as at 9600). Only the true-baud test runs at 9600, over one
// coarse station (~90 points, ~2.5 s).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "Loopback.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "devices/PanTiltEmulator.hpp"
#include "slam/Slam.hpp"

namespace traverse::test {
namespace {

constexpr double kSpeed = 20.0;  // SPEED: survey clock and line pace, times real

// The emulator as these tests run it: `speed` times the true line and clock, and a 0.3 s boot
// (a real Uno boots in ~2 s; the driver waits for the banner either way).
devices::PanTiltEmulatorSettings emulatorAt(double speed) {
  devices::PanTiltEmulatorSettings e;
  e.speed = speed;
  e.resetSeconds = 0.3;
  return e;
}

std::string survey(double stepDeg) {
  sim::SimulationSettings s;
  s.rig = "static-pantilt";
  s.seed = 1;
  s.pantilt.stepDeg = stepDeg;
  s.writeReference = false;
  return simulatedSession("flat-4-rooms", s);
}

const devices::PanTiltSession& loaded(const std::string& dir) {
  static std::map<std::string, devices::PanTiltSession> cache;
  auto it = cache.find(dir);
  if (it == cache.end()) {
    auto s = devices::loadPanTiltSession(dir + "/recording.bag");
    EXPECT_TRUE(s.ok()) << s.error().message;
    it = cache.emplace(dir, s.ok() ? std::move(*s) : devices::PanTiltSession{}).first;
  }
  return it->second;
}

struct PanTiltRun {
  devices::PanTiltEmulatorReport sent;
  Result<devices::RecordReport> report = Error::invalid("not run");
  devices::PanTiltSession recorded;
};

PanTiltRun recordEmulatedPanTilt(const devices::PanTiltSession& session,
                                 devices::PanTiltEmulatorSettings e, const std::string& bag) {
  PanTiltRun run;
  devices::RecorderSettings rs;
  rs.out = bag;
  rs.pantiltResetSeconds = e.resetSeconds + 0.5;
  run.report = recordFromPty(
      [&](const std::function<void(const std::string&)>& ready) {
        e.ready = ready;
        auto r = devices::runPanTiltEmulator(session, e);
        EXPECT_TRUE(r.ok()) << r.error().message;
        if (r.ok()) run.sent = *r;
      },
      rs, [](devices::RecorderSettings& s, const std::string& tty) { s.pantilt = tty; });
  if (run.report.ok()) {
    auto r = devices::loadPanTiltSession(bag);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (r.ok()) run.recorded = std::move(*r);
    if (!r.ok()) {  // what the recorder saw instead
      for (const auto& ev : readEvents(bag)) std::cout << "event: " << ev << "\n";
    }
  }
  std::cout << "emulator: " << run.sent.stationsSent << " stations (" << run.sent.stationsSkipped
            << " skipped), " << run.sent.pointsSent << " points, " << run.sent.packetsSent
            << " packets, " << run.sent.bytesSent << " bytes in " << run.sent.seconds << " s ("
            << run.sent.bytesPerSecond << " bytes/s, survey lag " << run.sent.lag << " s); "
            << run.recorded.stations.size() << " stations recorded\n";
  return run;
}

// The quantisation of a point: range 0.5 cm, pan and tilt 0.005 deg each (a 0.0071 deg
// direction error at most), plus float rounding.
double tolerance(const Eigen::Vector3f& p) {
  return 0.005 + p.norm() * 0.005 * std::sqrt(2.0) * M_PI / 180.0 + 1e-4;
}

// Station `r` is station `s`, point for point within the quantisation; the worst error [m].
double expectSameStation(const devices::PanTiltSession::Station& r,
                         const devices::PanTiltSession::Station& s) {
  EXPECT_EQ(r.index, s.index);
  EXPECT_EQ(r.cloud.size(), s.cloud.size()) << "station " << s.index;
  if (r.cloud.size() != s.cloud.size()) return 1e9;
  double worst = 0;
  std::size_t outside = 0, strength = 0;
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    const Eigen::Vector3f sp = s.cloud.positions[i] + s.cloud.origin.cast<float>();
    const Eigen::Vector3f rp = r.cloud.positions[i] + r.cloud.origin.cast<float>();
    const double e = (rp - sp).norm();
    worst = std::max(worst, e);
    outside += e > tolerance(sp);
    strength += std::lround(s.cloud.intensity[i]) != std::lround(r.cloud.intensity[i]);
  }
  EXPECT_EQ(outside, 0u) << "station " << s.index << ": points beyond the quantisation";
  EXPECT_EQ(strength, 0u) << "station " << s.index << ": strengths differ";
  return worst;
}

void expectSamePackets(const devices::PanTiltSession& r, const devices::PanTiltSession& s) {
  ASSERT_EQ(r.packets.size(), s.packets.size());
  for (std::size_t i = 0; i < s.packets.size(); ++i)
    EXPECT_EQ(r.packets[i].odometry.text(), s.packets[i].odometry.text()) << "packet " << i;
}

std::vector<Eigen::Vector3d> slamStations(const std::string& bag, const std::string& out) {
  slam::SlamConfig c;
  c.processName = "pan-tilt recording";
  c.profile = "static-pantilt";
  c.bagPath = bag;
  c.minRange = 0.1;
  c.maxRange = 30.0;
  auto r = slam::runSlam(c, out);
  EXPECT_TRUE(r.ok()) << r.error().message;
  std::vector<Eigen::Vector3d> poses;
  if (r.ok()) {
    for (const auto& p : r->trajectory.poses()) poses.push_back(p.translation);
  }
  return poses;
}

// Every station and packet of the survey, in order, within the protocol's quantisation; and
// the static-pantilt SLAM of the recording is the SLAM of the simulator's bag.
TEST(RecordPanTilt, StationsAndPacketsMatchTheSimulation) {
  const std::string dir = scratchDir();
  const std::string simDir = survey(5.0);
  const auto& sim = loaded(simDir);
  auto e = emulatorAt(kSpeed);
  auto run = recordEmulatedPanTilt(sim, e, dir + "/pantilt.bag");
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  ASSERT_EQ(sim.stations.size(), 11u);
  EXPECT_EQ(run.sent.stationsSent, sim.stations.size());
  EXPECT_EQ(run.sent.stationsSkipped, 0u);
  ASSERT_EQ(run.recorded.stations.size(), sim.stations.size());
  double worst = 0;
  for (std::size_t k = 0; k < sim.stations.size(); ++k)
    worst = std::max(worst, expectSameStation(run.recorded.stations[k], sim.stations[k]));
  expectSamePackets(run.recorded, sim);
  EXPECT_EQ(run.report->pantiltBadChecksums + run.report->pantiltBadLines, 0u);
  EXPECT_EQ(run.report->pantiltLostPoints, 0u);
  EXPECT_EQ(run.report->queueDrops, 0u);
  EXPECT_EQ(run.sent.droppedBytes, 0u);
  EXPECT_EQ(countEvents(dir + "/pantilt.bag", "connected"), 1u);
  // Measured 0 mm: the simulator's ranges are whole cm and its raster whole degrees, which
  // the protocol carries exactly; the bound is each point's quantisation (tolerance()).
  std::cout << "every point within " << worst * 1e3 << " mm of the simulation's\n";

  const auto a = slamStations(simDir + "/recording.bag", dir + "/slam-sim");
  const auto b = slamStations(dir + "/pantilt.bag", dir + "/slam-live");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 11u);
  double apart = 0;
  for (std::size_t i = 0; i < a.size(); ++i) apart = std::max(apart, (a[i] - b[i]).norm());
  std::cout << "static-pantilt SLAM of " << a.size() << " stations: poses at most " << apart * 1e3
            << " mm apart (simulator's bag vs recording)\n";
  // Measured 5e-12 mm (the same points and packets give the same stations); bound 1 mm.
  EXPECT_LE(apart, 0.001);
}

// At the true 9600 baud: the line carries 960 bytes/s and no more, the raster runs at the
// line's pace (about 40 points/s with these lines) and the station arrives whole.
TEST(RecordPanTilt, OneStationAtTheTrueBaudRate) {
  const std::string dir = scratchDir();
  const auto& sim = loaded(survey(15.0));
  ASSERT_FALSE(sim.stations.empty());
  const auto& first = sim.stations.front();
  auto e = emulatorAt(1.0);  // the true 9600 baud
  e.duration = first.end - first.start + 0.05;
  auto run = recordEmulatedPanTilt(sim, e, dir + "/pantilt.bag");
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  ASSERT_EQ(run.recorded.stations.size(), 1u);
  expectSameStation(run.recorded.stations.front(), first);
  double bytes = 0;
  for (std::size_t i = 0; i < first.cloud.size(); ++i) {
    const auto p = devices::panTiltPointOf(first.cloud.positions[i], first.cloud.intensity[i]);
    bytes += static_cast<double>(sensors::encodePanTilt(*p).size());
  }
  const double lineRate = 960.0 / (bytes / static_cast<double>(first.cloud.size()));
  const auto& r = run.recorded.stations.front();
  const double pointsPerSecond = static_cast<double>(r.cloud.size()) / (r.end - r.start);
  std::cout << first.cloud.size() << " points, " << bytes / first.cloud.size()
            << " bytes a line: the line carries " << lineRate << " points/s; measured "
            << pointsPerSecond << " points/s, the emulator sent " << run.sent.bytesPerSecond
            << " bytes/s\n";
  // Never faster than the line; within 10 % of it (the host reads every 20 ms and the S
  // line's arrival starts the clock). Measured 41.2 points/s for the line's 40.8 (1 % over:
  // the S line's own bytes are not in the window) and 867 bytes/s over the open line.
  EXPECT_LE(run.sent.bytesPerSecond, 960.0 * 1.01);
  EXPECT_LE(pointsPerSecond, lineRate * 1.05);
  EXPECT_GE(pointsPerSecond, lineRate * 0.9);
}

// Random bytes after every 40th line and every 97th line's checksum broken: counted, the
// lines hit skipped, every station still recorded (short by the points hit, an event).
TEST(RecordPanTilt, GarbageAndBadChecksumsAreCountedNeverACrash) {
  const std::string dir = scratchDir();
  const auto& sim = loaded(survey(5.0));
  auto e = emulatorAt(kSpeed);
  e.garbageEvery = 40;
  e.badEvery = 97;
  e.duration = sim.stations.at(3).end - sim.stations.front().start + 0.05;
  auto run = recordEmulatedPanTilt(sim, e, dir + "/pantilt.bag");
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& rep = *run.report;
  std::cout << run.sent.damaged << " checksums broken, " << run.sent.garbageBytes
            << " garbage bytes; the driver counted " << rep.pantiltBadChecksums
            << " bad checksums, " << rep.pantiltBadLines << " bad lines, " << rep.pantiltLostPoints
            << " points lost\n";
  // Measured: 28 broken, 97 bad checksums + 12 bad lines counted, 97 points lost.
  EXPECT_GT(run.sent.damaged, 10u);
  EXPECT_GE(rep.pantiltBadChecksums + rep.pantiltBadLines, run.sent.damaged);
  EXPECT_GT(rep.pantiltLostPoints, 0u);
  EXPECT_GE(run.recorded.stations.size() + 1, run.sent.stationsSent);  // an E may be hit
  EXPECT_GE(countEvents(dir + "/pantilt.bag", "bad_lines"), 1u);
  EXPECT_GE(countEvents(dir + "/pantilt.bag", "points_lost"), 1u);
}

// Silent for 3 s: reported within the silence time, the driver reopens the line and the
// stations after it are recorded.
TEST(RecordPanTilt, ASilenceIsReportedAndReconnected) {
  const std::string dir = scratchDir();
  const auto& sim = loaded(survey(5.0));
  auto e = emulatorAt(kSpeed);
  e.silentAt = 2.0;
  e.silentFor = 3.0;
  e.duration = sim.stations.at(6).end - sim.stations.front().start + 0.05;
  auto run = recordEmulatedPanTilt(sim, e, dir + "/pantilt.bag");
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& rep = *run.report;
  ASSERT_GE(rep.gaps.size(), 1u);
  const auto& gap = rep.gaps.front();
  std::cout << "gap " << gap.end - gap.start << " s, " << rep.pantiltSessions << " sessions, "
            << run.recorded.stations.size() << " of " << run.sent.stationsSent
            << " stations recorded\n";
  EXPECT_GT(gap.end, gap.start);
  EXPECT_GE(gap.end - gap.start, 2.5);  // measured 3.08 s; the 3 s less the reads' granularity
  EXPECT_GE(rep.pantiltSessions, 2u);
  EXPECT_GE(countEvents(dir + "/pantilt.bag", "silent"), 1u);
  EXPECT_GE(countEvents(dir + "/pantilt.bag", "reconnected"), 1u);
  ASSERT_GE(run.recorded.stations.size(), 2u);
  EXPECT_GT(run.recorded.stations.back().start, gap.end);              // recorded after the gap
  EXPECT_GE(run.recorded.stations.size() + 1, run.sent.stationsSent);  // one cut by the gap
}

// Unplugged for 1 s (the pty closed, a new one behind the same link): the Arduino boots
// again, the driver opens the new line, waits for its banner, arms it, and records on.
TEST(RecordPanTilt, AnUnplugIsReconnectedAfterTheBoot) {
  const std::string dir = scratchDir();
  const auto& sim = loaded(survey(5.0));
  auto e = emulatorAt(kSpeed);
  e.link = dir + "/pantilt0";
  e.closeAt = 2.0;
  e.closeFor = 1.0;
  e.duration = sim.stations.at(6).end - sim.stations.front().start + 0.05;
  auto run = recordEmulatedPanTilt(sim, e, dir + "/pantilt.bag");
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& rep = *run.report;
  ASSERT_GE(rep.gaps.size(), 1u);
  const auto& gap = rep.gaps.front();
  std::cout << "gap " << gap.end - gap.start << " s, " << rep.pantiltSessions << " sessions, "
            << run.sent.ptys << " ptys, " << run.sent.boots << " boots, "
            << run.recorded.stations.size() << " of " << run.sent.stationsSent
            << " stations recorded\n";
  EXPECT_EQ(run.sent.ptys, 2u);
  EXPECT_EQ(run.sent.boots, 2u);
  EXPECT_GE(rep.pantiltSessions, 2u);
  // Measured 1.38 s: the 1 s unplug, the 0.3 s boot, the reopen; 6 of 6 stations (the
  // unplug fell on a leg).
  EXPECT_GE(gap.end - gap.start, 1.0);
  EXPECT_GE(countEvents(dir + "/pantilt.bag", "reconnected"), 1u);
  ASSERT_GE(run.recorded.stations.size(), 2u);
  EXPECT_GT(run.recorded.stations.back().start, gap.end);
  EXPECT_GE(run.recorded.stations.size() + 1, run.sent.stationsSent);  // one cut at most
}

}  // namespace
}  // namespace traverse::test
