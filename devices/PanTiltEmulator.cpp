#include "devices/PanTiltEmulator.hpp"

#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <thread>

#include "devices/FaultWindow.hpp"
#include "devices/Pty.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using sensors::PanTiltKind;
constexpr double kDeg = M_PI / 180.0;
constexpr std::size_t kTxBuffer = 64;  // the Uno's serial transmit buffer [bytes]
constexpr double kArmWait = 1.0;       // [s] wall a stop waits for G
constexpr double kHeartbeat = 0.5;     // [s] wall without a line before an H

struct Event {
  enum Kind { Start, Point, End, Packet } kind = Start;
  double due = 0.0;  // [s] of survey time
  std::int32_t station = 0;
  sensors::PanTiltPoint point;
  sensors::PanTiltOdometry odometry;
};

std::vector<Event> timeline(const PanTiltSession& s, double duration) {
  std::vector<Event> out;
  double t0 = std::numeric_limits<double>::infinity();
  for (const auto& st : s.stations) t0 = std::min(t0, st.start);
  for (const auto& p : s.packets) t0 = std::min(t0, p.time);
  for (const auto& st : s.stations) {
    out.push_back({Event::Start, st.start - t0, st.index, {}, {}});
    const auto n = st.cloud.size();
    const double dt = n > 0 ? (st.end - st.start) / static_cast<double>(n) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const float intensity = st.cloud.intensity.empty() ? 0.0f : st.cloud.intensity[i];
      const auto p = panTiltPointOf(st.cloud.positions[i], intensity);
      if (p)
        out.push_back(
            {Event::Point, st.start - t0 + dt * static_cast<double>(i), st.index, *p, {}});
    }
    out.push_back({Event::End, st.end - t0, st.index, {}, {}});
  }
  for (const auto& p : s.packets) out.push_back({Event::Packet, p.time - t0, 0, {}, p.odometry});
  std::stable_sort(out.begin(), out.end(),
                   [](const Event& a, const Event& b) { return a.due < b.due; });
  if (duration > 0) {
    out.erase(
        std::find_if(out.begin(), out.end(), [&](const Event& e) { return e.due > duration; }),
        out.end());
  }
  return out;
}

class Emulator {
 public:
  Emulator(const PanTiltSession& session, const PanTiltEmulatorSettings& s,
           const Progress& progress)
      : s_(s), progress_(progress), events_(timeline(session, s.duration)), rng_(21) {}

  Result<PanTiltEmulatorReport> run() {
    start_ = Clock::now();
    auto last = start_;
    while (!stopped() && (cursor_ < events_.size() || !out_.empty())) {  // the last bytes too
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      credit_ = std::min(credit_ + dt * pace(), std::max(64.0, pace() * 0.02));
      if (booted_) (held_ ? report_.lag : clock_) += dt * s_.speed;
      held_ = false;
      const double t = wall();
      if (inFaultWindow(t, s_.closeAt, s_.closeFor)) {
        unplug();
        skipDue();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (!pty_) TRAVERSE_TRY(plugIn(t));
      const bool silent = inFaultWindow(t, s_.silentAt, s_.silentFor);
      serveCommands(silent || t < bootUntil_);
      if (t < bootUntil_) continue;
      if (!banner_) boot(t);
      if (silent) {
        mute_ = true;
        sendDue();
        mute_ = false;
        out_.clear();
      } else {
        sendDue();
        if (out_.empty() && t - lastLine_ > kHeartbeat && push(sensors::panTiltHeartbeat()))
          ++report_.heartbeats;
      }
      flush(t);
      if (cursor_ % 128 == 0)
        progress_.report(static_cast<double>(cursor_) / events_.size(), "sending the survey");
    }
    drain();
    unplug();
    report_.seconds = wall();
    report_.bytesPerSecond = open_ > 0 ? static_cast<double>(report_.bytesSent) / open_ : 0.0;
    return report_;
  }

 private:
  bool stopped() const { return (s_.stop && s_.stop()) || progress_.cancelled(); }
  double wall() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double pace() const { return s_.baud / 10.0 * s_.speed; }  // [bytes/s]

  Status plugIn(double t) {
    auto p = openPty(s_.link);
    if (!p) return p.error();
    pty_ = std::move(*p);
    ++report_.ptys;
    openedAt_ = t;
    bootUntil_ = t + s_.resetSeconds;  // the Uno resets when the port is opened
    banner_ = false;
    if (s_.ready) s_.ready(s_.link.empty() ? pty_->path : s_.link);
    return {};
  }

  void boot(double t) {
    banner_ = true;
    booted_ = true;  // the survey's clock runs from the first banner on
    ++report_.boots;
    scan_ = odometry_ = armed_ = active_ = false;
    out_.clear();
    push(sensors::panTiltReady("TRAVERSE-PANTILT 1"));
    lastLine_ = t;
  }

  void unplug() {
    if (!pty_) return;
    open_ += wall() - openedAt_;
    pty_.reset();  // the driver's reads now fail: the line hung up
    removePtyLink(s_.link);
    banner_ = active_ = false;
    out_.clear();
  }

  // A closed master hangs the line up and drops what the reader has not read yet: wait (1 s
  // at most) until the host has taken the last lines, seen empty three times 20 ms apart
  // (the kernel moves written bytes to the reader's queue a little later).
  void drain() {
    const auto until = Clock::now() + std::chrono::seconds(1);
    int empty = 0;
    while (pty_ && !stopped() && Clock::now() < until && empty < 3) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      int queued = 0;
      if (::ioctl(pty_->slave.get(), FIONREAD, &queued) != 0) return;
      empty = queued > 0 ? 0 : empty + 1;
    }
  }

  void skipDue() {  // the survey goes on while the line is down
    while (cursor_ < events_.size() && events_[cursor_].due <= clock_) ++cursor_;
    active_ = false;
  }

  void serveCommands(bool deaf) {
    pollfd p{pty_->master.get(), POLLIN, 0};
    if (::poll(&p, 1, 2) <= 0 || !(p.revents & POLLIN)) return;
    std::uint8_t buffer[256];
    const ssize_t n = ::read(pty_->master.get(), buffer, sizeof buffer);
    if (n <= 0 || deaf) return;  // the bootloader or a stalled sketch hears nothing
    for (const auto& m : commands_.feed(buffer, static_cast<std::size_t>(n))) {
      ++report_.commands;
      if (m.kind == PanTiltKind::Modes) {
        scan_ = m.scan;
        odometry_ = m.odometryOn;
      } else if (m.kind == PanTiltKind::Start) {
        armed_ = true;
      }
    }
  }

  // The line into the transmit buffer; false when it does not fit yet (the sketch blocks).
  bool push(std::string line) {
    if (!mute_ && out_.size() + line.size() > kTxBuffer) return false;
    if (s_.badEvery > 0 && ++lines_ % s_.badEvery == 0) {
      char& digit = line[line.size() - 3];  // the checksum's last hex digit
      digit = digit == '0' ? '1' : '0';
      ++report_.damaged;
    }
    ++report_.linesSent;
    if (mute_) return true;
    out_.insert(out_.end(), line.begin(), line.end());
    if (s_.garbageEvery > 0 && report_.linesSent % s_.garbageEvery == 0) {
      std::uniform_int_distribution<int> byte(0, 255);
      for (int k = 0; k < 37; ++k) out_.push_back(static_cast<std::uint8_t>(byte(rng_)));
      report_.garbageBytes += 37;
    }
    return true;
  }

  bool emit(const Event& e) {
    switch (e.kind) {
      case Event::Start:
        if (!(scan_ && armed_)) {  // waiting for G (the survey's clock stands meanwhile)
          if (armWaitFrom_ < 0) armWaitFrom_ = wall();
          if (wall() - armWaitFrom_ < kArmWait) return false;
        }
        armWaitFrom_ = -1.0;
        if (!scan_ || !armed_) {
          ++report_.stationsSkipped;
          return true;
        }
        if (!push(sensors::panTiltStationStart(e.station))) return false;
        armed_ = false;
        active_ = true;
        points_ = 0;
        return true;
      case Event::Point:
        if (!active_) return true;
        if (!push(sensors::encodePanTilt(e.point))) return false;
        ++points_;
        ++report_.pointsSent;
        return true;
      case Event::End:
        if (!active_) return true;
        if (!push(sensors::panTiltStationEnd(e.station, points_))) return false;
        active_ = false;
        ++report_.stationsSent;
        return true;
      case Event::Packet:
        if (!odometry_) {
          ++report_.packetsSkipped;
          return true;
        }
        if (!push(sensors::encodePanTilt(e.odometry))) return false;
        ++report_.packetsSent;
        return true;
    }
    return true;
  }

  void sendDue() {
    while (cursor_ < events_.size() && events_[cursor_].due <= clock_) {
      if (!emit(events_[cursor_])) {
        held_ = true;  // the survey's clock waits for the line (or for G)
        return;
      }
      ++cursor_;
    }
  }

  // Writes what the line's pace allows; what the host's buffer cannot take is lost.
  void flush(double t) {
    if (!pty_) return;
    const PacedWrite w = writePaced(*pty_, out_, credit_);
    report_.bytesSent += w.sent;
    report_.droppedBytes += w.dropped;
    if (w.sent + w.dropped > 0) lastLine_ = t;
  }

  const PanTiltEmulatorSettings& s_;
  const Progress& progress_;
  std::vector<Event> events_;
  std::mt19937 rng_;
  PanTiltEmulatorReport report_;
  Clock::time_point start_;
  std::optional<Pty> pty_;
  sensors::PanTiltParser commands_;
  std::vector<std::uint8_t> out_;
  std::size_t cursor_ = 0, lines_ = 0;
  std::int32_t points_ = 0;
  double clock_ = 0.0, credit_ = 0.0, bootUntil_ = 0.0, lastLine_ = 0.0;
  double openedAt_ = 0.0, open_ = 0.0, armWaitFrom_ = -1.0;
  bool booted_ = false, banner_ = false, held_ = false, mute_ = false;
  bool scan_ = false, odometry_ = false, armed_ = false, active_ = false;
};

}  // namespace

std::optional<sensors::PanTiltPoint> panTiltPointOf(const Eigen::Vector3f& p, float intensity) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double r = std::sqrt(x * x + y * y + z * z);
  const long cm = std::lround(r * 100.0);
  if (!(cm >= 1 && cm <= 4000)) return std::nullopt;
  sensors::PanTiltPoint out;
  out.rangeCm = static_cast<std::int32_t>(cm);
  out.panCdeg = static_cast<std::int32_t>(std::lround(std::atan2(y, x) / kDeg * 100.0));
  out.tiltCdeg =
      static_cast<std::int32_t>(std::lround(std::atan2(z, std::hypot(x, y)) / kDeg * 100.0));
  out.strength = static_cast<std::int32_t>(std::clamp(std::lround(intensity), 0L, 255L));
  return out;
}

Eigen::Vector3f panTiltPosition(const sensors::PanTiltPoint& p) {
  const double r = p.rangeCm / 100.0, pan = p.panCdeg / 100.0 * kDeg,
               tilt = p.tiltCdeg / 100.0 * kDeg;
  return Eigen::Vector3d(r * std::cos(tilt) * std::cos(pan), r * std::cos(tilt) * std::sin(pan),
                         r * std::sin(tilt))
      .cast<float>();
}

Result<PanTiltSession> loadPanTiltSession(const std::string& path, const std::string& cloudTopic,
                                          const std::string& packetTopic) {
  auto bag = BagReader::open(path);
  if (!bag) return bag.error();
  BagQuery q;
  q.topics = {cloudTopic, packetTopic};
  PanTiltSession out;
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    if (m.connection->topic == cloudTopic) {
      auto msg = ros::decode<msg::PointCloud2>(m.data, m.size);
      if (!msg) return msg.error();
      auto cloud = ros::toPointCloud(*msg);
      if (!cloud) return cloud.error();
      out.stations.push_back({static_cast<std::int32_t>(msg->header.seq), msg->header.stamp.toSec(),
                              m.time.toSec(), std::move(*cloud)});
      return {};
    }
    const auto text = ros::decodeString(m.data, m.size);
    if (!text) return Error::format(path + ": " + text.error().message + " on " + packetTopic);
    auto packet = sensors::decodePanTiltBody(*text);
    if (!packet || packet->kind != PanTiltKind::Odometry)
      return Error::format(path + ": '" + *text + "' on " + packetTopic + " is no O,cm,deg packet");
    out.packets.push_back({m.time.toSec(), packet->odometry});
    return {};
  });
  if (!st) return st.error();
  if (out.stations.empty())
    return Error::format(path + " holds no station clouds on " + cloudTopic);
  return out;
}

Status PanTiltEmulatorSettings::validate() const {
  if (!(baud >= 1200 && baud <= 1000000))
    return Error::invalid("the baud rate must be 1200 .. 1000000");
  if (!(speed >= 1.0 && speed <= 1000.0)) return Error::invalid("the speed must be 1 .. 1000");
  if (!(resetSeconds >= 0 && resetSeconds <= 30)) return Error::invalid("the reset is 0 .. 30 s");
  TRAVERSE_TRY(checkFaultWindow(silentAt, silentFor, "a silence"));
  TRAVERSE_TRY(checkFaultWindow(closeAt, closeFor, "a closed line"));
  if (!(duration >= 0)) return Error::invalid("the duration must be >= 0 s");
  return {};
}

Result<PanTiltEmulatorReport> runPanTiltEmulator(const PanTiltSession& session,
                                                 const PanTiltEmulatorSettings& settings,
                                                 const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  Emulator e(session, settings, progress);
  return e.run();
}

}  // namespace traverse::devices
