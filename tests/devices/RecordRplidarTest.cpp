// Issue 12: the Slamtec RPLidar A1 (serial, 115200 8N1) through its emulator on a
// pseudo-terminal, the driver and the recorder: the horizontal scanner of a simulated
// rover-2d drive through lab-13m sent as SCAN nodes and as EXPRESS_SCAN capsules and
// recorded as /scan_horizontal in the simulator's own form; health warnings and errors, a
// 5 s silence, garbage and damaged nodes and capsules; and the rover-2d SLAM with the
// recorded scans against the SLAM of the session's own bag. Streams run at the line's real pace,
// so each test takes its session's length (3-10 s) plus about a second.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <thread>

#include "Loopback.hpp"
#include "SessionImu.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "core/Trajectory.hpp"
#include "devices/HokuyoEmulator.hpp"  // loadLaserScans
#include "devices/RplidarEmulator.hpp"
#include "io/bag/BagReader.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"

namespace traverse::test {
namespace {

// 12 s of the rover (lab-13m, rover-2d: 360 beams at 5.5 Hz), shared by every test here.
const std::string& roverSession() {
  static const std::string session = roverLabSession();
  return session;
}

const std::vector<msg::LaserScan>& roverScans() {
  static const std::vector<msg::LaserScan> scans = [] {
    auto loaded = devices::loadLaserScans(roverSession() + "/recording.bag", "/scan_horizontal");
    EXPECT_TRUE(loaded.ok()) << loaded.error().message;
    return loaded.ok() ? *loaded : std::vector<msg::LaserScan>{};
  }();
  return scans;
}

// The motor as the test sees it (a pseudo-terminal has no DTR line).
struct MotorLog {
  std::atomic<int> on{0}, off{0};
};
class LoggedMotor : public devices::MotorControl {
 public:
  explicit LoggedMotor(MotorLog& log) : log_(log) {}
  Status setMotor(bool on) override {
    ++(on ? log_.on : log_.off);
    return {};
  }

 private:
  MotorLog& log_;
};

struct EmulatedRun {
  devices::RplidarEmulatorReport sent;
  Result<devices::RecordReport> report = Error::invalid("not run");
  MotorLog motor;
};

// The emulator with `e`'s faults on a pty, recorded into `bagPath` (express or SCAN mode);
// the recorder stops 0.5 s after the emulator finishes (60 s at the most).
void recordEmulatedRplidar(devices::RplidarEmulatorSettings e, bool express,
                           const std::string& bagPath, EmulatedRun& run) {
  devices::RecorderSettings rs;
  rs.out = bagPath;
  rs.rplidarExpress = express;
  rs.rplidarMotor = [&](devices::SerialPort&) { return std::make_unique<LoggedMotor>(run.motor); };
  run.report = recordFromPty(
      [&](const std::function<void(const std::string&)>& ready) {
        e.ready = ready;
        auto r = devices::runRplidarEmulator(roverScans(), e);
        EXPECT_TRUE(r.ok()) << r.error().message;
        if (r.ok()) run.sent = *r;
      },
      rs, [](devices::RecorderSettings& s, const std::string& tty) { s.rplidar = tty; });
}

bool noReturn(float r, const msg::LaserScan& s) {
  return !std::isfinite(r) || r < s.rangeMin || r > s.rangeMax;
}

// Every beam within `tolerance` [m], or no return on both.
bool sameScan(const msg::LaserScan& a, const msg::LaserScan& b, float tolerance) {
  if (a.ranges.size() != b.ranges.size()) return false;
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    const bool noneA = noReturn(a.ranges[i], a), noneB = !std::isfinite(b.ranges[i]);
    if (noneA != noneB) return false;
    if (!noneA && std::abs(a.ranges[i] - b.ranges[i]) > tolerance) return false;
  }
  return true;
}

struct Matched {
  std::size_t first = 0, last = 0, count = 0;  // source indices of the first and last match
  double offset = 0.0;                         // [s] mean recorded - simulated stamp
  double worstStamp = 0.0;                     // [s] stamp spacing against the simulation's
  double worstRange = 0.0;                     // [m]
};

// Each recorded scan is a simulated one, in order; with `contiguous`, none skipped between
// the first and the last (and the stamps compared throughout).
Matched matchScans(const std::vector<msg::LaserScan>& recorded, float tolerance,
                   bool contiguous = true) {
  const auto& source = roverScans();
  Matched out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    while (j < source.size() && !sameScan(source[j], recorded[i], tolerance)) ++j;
    if (j == source.size()) {
      ADD_FAILURE() << "recorded scan " << i << " is none of the simulation's";
      return out;
    }
    if (i == 0) out.first = j;
    if (contiguous) {
      EXPECT_EQ(j, out.first + i) << "a scan is missing before recorded scan " << i;
    }
    out.offset +=
        (recorded[i].header.stamp.toSec() - source[j].header.stamp.toSec()) / recorded.size();
    const double dr = recorded[i].header.stamp.toSec() - recorded[0].header.stamp.toSec();
    const double ds = source[j].header.stamp.toSec() - source[out.first].header.stamp.toSec();
    if (contiguous) out.worstStamp = std::max(out.worstStamp, std::abs(dr - ds));
    for (std::size_t b = 0; b < recorded[i].ranges.size(); ++b) {
      if (std::isfinite(recorded[i].ranges[b])) {
        out.worstRange =
            std::max(out.worstRange, double(std::abs(recorded[i].ranges[b] - source[j].ranges[b])));
      }
    }
    out.last = j++;
    ++out.count;
  }
  return out;
}

void expectSimulatorForm(const msg::LaserScan& r, const msg::LaserScan& sim) {
  EXPECT_EQ(r.header.frameId, sim.header.frameId);
  EXPECT_EQ(r.ranges.size(), sim.ranges.size());
  EXPECT_FLOAT_EQ(r.angleMin, sim.angleMin);
  EXPECT_FLOAT_EQ(r.angleMax, sim.angleMax);
  EXPECT_FLOAT_EQ(r.angleIncrement, sim.angleIncrement);
  EXPECT_FLOAT_EQ(r.rangeMin, sim.rangeMin);
  EXPECT_FLOAT_EQ(r.rangeMax, sim.rangeMax);
  EXPECT_NEAR(r.scanTime, sim.scanTime, 0.001);  // 360 samples of GET_SAMPLERATE's 505 µs
}

// SCAN nodes carry 1/64 degree and 1/4 mm: the simulation's 1-degree beams land on their own
// bins and its 0.5 mm ranges come back exactly (float rounding aside); every revolution is
// recorded but the last (never ended by a next one); and
// the SLAM on them is the SLAM on the simulator's bag.
TEST(RecordRplidar, ScanNodesMatchTheSimulationEveryRevolution) {
  const std::string dir = scratchDir();
  const std::string bag = dir + "/rplidar_scan.bag";
  devices::RplidarEmulatorSettings e;
  e.duration = 6.0;
  EmulatedRun run;
  recordEmulatedRplidar(e, false, bag, run);
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto recorded = readLaserScans(bag, "/scan_horizontal");
  const auto& sent = run.sent;
  std::cout << "emulator: " << sent.scansSent << " revolutions, " << sent.samplesSent
            << " samples, " << sent.bytesSent << " bytes in " << sent.seconds << " s ("
            << sent.samplesPerSecond << " samples/s, " << sent.samplesPerScan
            << " per revolution, line load " << 100.0 * sent.bytesSent / sent.seconds / 11520.0
            << " %, worst lateness " << sent.worstLateness * 1e3 << " ms); recorded "
            << recorded.size() << "\n";
  ASSERT_GT(recorded.size(), 25u);  // 6 s at 5.5 Hz = 33, less the start-up
  EXPECT_EQ(recorded.size() + 1, sent.scansSent);  // all sent whole but the last
  EXPECT_EQ(run.report->rplidarScans, recorded.size());
  EXPECT_EQ(run.report->rplidarBadNodes, 0u);
  EXPECT_EQ(run.report->queueDrops, 0u);
  EXPECT_EQ(sent.droppedBytes, 0u);
  const auto m = matchScans(recorded, 0.125e-3f + 1e-5f);  // distance_q2 + float rounding
  EXPECT_EQ(m.count, recorded.size());
  expectSimulatorForm(recorded.front(), roverScans().front());
  std::cout << "every recorded scan is simulated scan " << m.first << ".." << m.last << " within "
            << m.worstRange * 1e3 << " mm; stamps within " << m.worstStamp * 1e3
            << " ms of the simulation's spacing\n";
  // The driver's clock model (sample n at t0 + n * period, t0 from the least delayed read)
  // is off only by GET_SAMPLERATE's whole µs: 505 for 505.05, 0.6 ms over 6 s, measured
  // 0.56 ms while the emulator itself ran up to 0.1 s late under a load of 6 on 2 cores.
  // Bound 5 ms: eight times the measured figure.
  EXPECT_LE(m.worstStamp, 0.005);
  // Switched on at each opening of the line, off at each session's end.
  EXPECT_GE(run.motor.on.load(), 1);
  EXPECT_EQ(run.motor.off.load(), run.motor.on.load());

  // The rover-2d SLAM of the session with its horizontal scans replaced by the recorded
  // ones (moved back onto the simulation's clock by the mean offset) equals the SLAM of the
  // session's own bag over the same scans.
  auto live = recorded;
  for (auto& r : live) r.header.stamp = msg::Time::fromSec(r.header.stamp.toSec() - m.offset);
  const std::string merged = dir + "/rplidar_session.bag";
  const auto replaced =
      replaceLaserScans(roverSession() + "/recording.bag", "/scan_horizontal", live, merged);
  ASSERT_TRUE(replaced.ok()) << replaced.error().message;
  auto simBag = BagReader::open(roverSession() + "/recording.bag");
  ASSERT_TRUE(simBag.ok());
  const double start = simBag->info().start.toSec();
  const slam::SlamInterval window{roverScans()[m.first].header.stamp.toSec() - start - 0.05,
                                  roverScans()[m.last].header.stamp.toSec() - start + 0.05};
  auto truth = readTum(roverSession() + "/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok());
  auto slamOf = [&](const std::string& bagPath, const std::string& out) {
    slam::SlamConfig c;
    c.profile = "rover-2d";
    c.bagPath = bagPath;
    c.intervals = {window};
    auto r = slam::runSlam(c, dir + "/" + out);
    EXPECT_TRUE(r.ok()) << r.error().message;
    return r.ok() ? r->trajectory : Trajectory{};
  };
  const auto a = slamOf(roverSession() + "/recording.bag", "slam-sim");
  const auto b = slamOf(merged, "slam-live");
  ASSERT_EQ(a.poses().size(), b.poses().size());
  ASSERT_GT(a.poses().size(), 25u);
  double worst = 0, worstTime = 0;
  for (std::size_t i = 0; i < a.poses().size(); ++i) {
    worstTime = std::max(worstTime, std::abs(a.poses()[i].time - b.poses()[i].time));
    worst = std::max(worst, (a.poses()[i].translation - b.poses()[i].translation).norm());
  }
  const auto ateA = slam::absoluteTrajectoryError(a, *truth);
  const auto ateB = slam::absoluteTrajectoryError(b, *truth);
  ASSERT_TRUE(ateA.ok() && ateB.ok());
  std::cout << "rover-2d SLAM of " << a.poses().size() << " scans: ATE RMSE " << ateA->rmse * 1e3
            << " mm on the simulator's bag, " << ateB->rmse * 1e3
            << " mm with the recorded scans; poses at most " << worst * 1e3 << " mm and "
            << worstTime * 1e3 << " ms apart\n";
  // Measured: ATE RMSE 3.48 mm and 3.39 mm, poses at most 2.8 mm and 0.28 ms apart (the
  // recorded stamps are the simulation's within 0.6 ms, which moves the matches a little).
  // Bounds: 2 ms, 1 cm (3.5 times the measured), the RMSEs within 2 mm of each other.
  EXPECT_LE(worstTime, 0.002);
  EXPECT_LE(worst, 0.01);
  EXPECT_LE(std::abs(ateA->rmse - ateB->rmse), 0.002);
  EXPECT_LE(ateB->rmse, 0.02);
}

// EXPRESS_SCAN capsules carry whole mm: within 0.5 mm; every revolution sent whole but the
// last.
TEST(RecordRplidar, ExpressCapsulesMatchTheSimulationEveryRevolution) {
  const std::string bag = scratchDir() + "/rplidar_express.bag";
  devices::RplidarEmulatorSettings e;
  e.duration = 6.0;
  EmulatedRun run;
  recordEmulatedRplidar(e, true, bag, run);
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto recorded = readLaserScans(bag, "/scan_horizontal");
  std::cout << "emulator: " << run.sent.scansSent << " revolutions in " << run.sent.capsulesSent
            << " capsules, " << run.sent.bytesSent << " bytes; recorded " << recorded.size()
            << "\n";
  ASSERT_GT(recorded.size(), 25u);
  // All sent whole but the last; and the first too in the rare run whose capsules began
  // exactly at a revolution's start (the driver leaves the first express revolution out).
  EXPECT_GE(recorded.size() + 2, run.sent.scansSent);
  EXPECT_LE(recorded.size() + 1, run.sent.scansSent);
  EXPECT_EQ(run.report->rplidarBadCapsules, 0u);
  const auto m = matchScans(recorded, 0.5e-3f + 1e-5f);
  EXPECT_EQ(m.count, recorded.size());
  expectSimulatorForm(recorded.front(), roverScans().front());
  std::cout << "express: within " << m.worstRange * 1e3 << " mm, stamps within "
            << m.worstStamp * 1e3 << " ms\n";
  EXPECT_LE(m.worstStamp, 0.005);  // as for SCAN nodes (measured 0.63 ms)
}

// Health 1: a warning event, scanning on. Health 2: an error event, RESET, healthy again,
// scanning on.
TEST(RecordRplidar, HealthWarningsAndErrorsAreHandled) {
  for (const std::uint8_t status : {1, 2}) {
    const std::string bag = scratchDir() + "/rplidar_health" + std::to_string(status) + ".bag";
    devices::RplidarEmulatorSettings e;
    e.duration = 2.5;
    e.healthStatus = status;
    e.healthError = 0x8001;
    EmulatedRun run;
    recordEmulatedRplidar(e, false, bag, run);
    ASSERT_TRUE(run.report.ok()) << run.report.error().message;
    const auto recorded = readLaserScans(bag, "/scan_horizontal");
    std::cout << "health " << int(status) << ": " << recorded.size() << " scans, "
              << run.sent.resets << " reset(s)\n";
    EXPECT_GT(recorded.size(), 8u);  // 2.5 s at 5.5 Hz = 13, less the start-up
    EXPECT_EQ(countEvents(bag, status == 1 ? "health_warning" : "health_error"), 1u);
    EXPECT_EQ(run.report->rplidarResets, status == 2 ? 1u : 0u);
    EXPECT_EQ(run.sent.resets, status == 2 ? 1u : 0u);
    if (status == 2) {
      EXPECT_EQ(countEvents(bag, "reset"), 1u);
    }
    EXPECT_EQ(matchScans(recorded, 0.125e-3f + 1e-5f).count, recorded.size());
  }
}

// Silent for 5 s from 2 s on: reported within 2 s (the recorder's 1 s silence and its
// 0.1 s turn), the line reopened and scanning again within 2 s of the device's return, and
// the gap in /traverse/events with its start and end. Then unplugged at 9 s for 1 s (the
// pseudo-terminal closed, a new one behind the same link): a second gap, reconnected within
// 2 s of the device coming back. The 2 s between the two leave room for the 2 s bound. The
// silence starts 2 s in, not 1 s: on a loaded machine (a clean-clone run with two tests at
// once) the driver's start (health, info, sample rate, SCAN, a whole revolution) once took
// more than 1 s, so no scan came before the silence and it was no gap; 2 s of the 12 s
// session remain after the unplug (another clean-clone run reconnected later than 1.5 s).
TEST(RecordRplidar, ASilenceAndAnUnplugAreReportedAndReconnected) {
  const std::string dir = scratchDir();
  const std::string bag = dir + "/rplidar_silent.bag";
  devices::RplidarEmulatorSettings e;
  e.duration = 12.0;  // the whole simulated session
  e.silentAt = 2.0;
  e.silentFor = 5.0;
  e.closeAt = 9.0;
  e.closeFor = 1.0;
  e.link = dir + "/ttyRPLIDAR";
  EmulatedRun run;
  recordEmulatedRplidar(e, false, bag, run);
  ASSERT_TRUE(run.report.ok()) << run.report.error().message;
  const auto& report = *run.report;
  for (const auto& g : report.gaps) {
    std::cout << std::fixed << std::setprecision(3) << "gap of " << g.device << " from " << g.start << " to " << g.end << " ("
              << g.end - g.start << " s)\n";
  }
  ASSERT_GE(report.gaps.size(), 2u);
  const auto gap = report.gaps[0], unplug = report.gaps[1];
  EXPECT_EQ(gap.device, "rplidar");
  ASSERT_GT(gap.end, 0.0);
  ASSERT_GT(unplug.end, 0.0);
  const auto events = firstGapEvents(bag);
  const double detected = events.detectedAt;
  std::cout << "silence reported " << detected - gap.start << " s after the last scan; gap "
            << gap.end - gap.start << " s for a 5 s silence, " << unplug.end - unplug.start
            << " s for a 1 s unplug; the line opened " << report.rplidarSessions << " times, "
            << run.sent.ptys << " pseudo-terminals\n";
  EXPECT_LE(detected - gap.start, 2.0);
  EXPECT_GE(detected - gap.start, 1.0);
  EXPECT_DOUBLE_EQ(events.reconnectedFrom, gap.start);
  EXPECT_DOUBLE_EQ(events.reconnectedAt, gap.end);
  // The last scan before the silence ends up to one revolution (0.18 s) before it; the first
  // after it needs a reopened line, three replies and a whole revolution.
  EXPECT_GE(gap.end - gap.start, 5.0);
  EXPECT_LE(gap.end - gap.start, 5.0 + 2.0);
  EXPECT_GE(unplug.end - unplug.start, 1.0);
  EXPECT_LE(unplug.end - unplug.start, 1.0 + 2.0);
  EXPECT_EQ(run.sent.ptys, 2u);
  EXPECT_GE(report.rplidarSessions, 3u);
  const auto recorded = readLaserScans(bag, "/scan_horizontal");
  EXPECT_EQ(matchScans(recorded, 0.125e-3f + 1e-5f, false).count, recorded.size());
}

// Garbage between revolutions, every 150th node with its check bit lost, every 20th capsule
// with a broken checksum: counted, never a crash, and the scans go on.
TEST(RecordRplidar, GarbageAndBadChecksumsAreCountedNeverACrash) {
  {
    const std::string bag = scratchDir() + "/rplidar_garbage.bag";
    devices::RplidarEmulatorSettings e;
    e.duration = 3.0;
    e.garbageEvery = 3;
    e.badEvery = 150;
    EmulatedRun run;
    recordEmulatedRplidar(e, false, bag, run);
    ASSERT_TRUE(run.report.ok()) << run.report.error().message;
    const auto& r = *run.report;
    std::cout << "scan mode: " << run.sent.damaged << " nodes damaged, " << run.sent.garbageBytes
              << " garbage bytes sent; " << r.rplidarBadNodes << " bad node windows, "
              << r.rplidarScans << " scans recorded\n";
    EXPECT_GE(r.rplidarBadNodes, run.sent.damaged / 2);  // each costs at least one window
    EXPECT_GT(run.sent.damaged, 20u);
    EXPECT_GT(r.rplidarScans, 8u);
    EXPECT_GE(countEvents(bag, "bad_data"), 1u);
  }
  {
    const std::string bag = scratchDir() + "/rplidar_badcapsules.bag";
    devices::RplidarEmulatorSettings e;
    e.duration = 3.0;
    e.badEvery = 20;
    EmulatedRun run;
    recordEmulatedRplidar(e, true, bag, run);
    ASSERT_TRUE(run.report.ok()) << run.report.error().message;
    const auto& r = *run.report;
    std::cout << "express: " << run.sent.damaged << " of " << run.sent.capsulesSent
              << " capsules damaged; " << r.rplidarBadCapsules << " counted, " << r.rplidarScans
              << " scans recorded\n";
    EXPECT_EQ(r.rplidarBadCapsules, run.sent.damaged);
    EXPECT_GT(run.sent.damaged, 5u);
    EXPECT_GT(r.rplidarScans, 8u);
  }
}

}  // namespace
}  // namespace traverse::test
