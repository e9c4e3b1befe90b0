#include "devices/RplidarEmulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <thread>

#include "devices/FaultWindow.hpp"
#include "devices/Pty.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using sensors::RplidarCommand;
using sensors::RplidarNode;
using sensors::RplidarType;
using Bytes = std::vector<std::uint8_t>;

struct Sample {
  RplidarNode node;
  double due = 0.0;  // [s] from the start
  bool lastOfScan = false;
};

std::vector<Sample> flatten(const std::vector<msg::LaserScan>& scans, double duration) {
  std::vector<Sample> out;
  if (scans.empty()) return out;
  const double first = scans.front().header.stamp.toSec();
  for (const auto& s : scans) {
    const double t0 = s.header.stamp.toSec() - first;
    if (duration > 0 && t0 > duration) break;
    const auto nodes = rplidarSamplesOf(s);
    const double dt = s.scanTime > 0
                          ? s.scanTime / static_cast<double>(std::max<std::size_t>(1, nodes.size()))
                          : static_cast<double>(s.timeIncrement);
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      out.push_back({nodes[j], t0 + static_cast<double>(j) * dt, j + 1 == nodes.size()});
    }
  }
  return out;
}

// Requests from the host: 0xA5 CMD, or 0xA5 CMD SIZE PAYLOAD CHECKSUM for CMD >= 0x80.
class RequestReader {
 public:
  struct Request {
    std::uint8_t command = 0;
    Bytes payload;
  };
  std::vector<Request> feed(const std::uint8_t* data, std::size_t n) {
    std::vector<Request> out;
    for (std::size_t i = 0; i < n; ++i) {
      buffer_.push_back(data[i]);
      if (buffer_[0] != 0xA5) {
        buffer_.clear();
        continue;
      }
      if (buffer_.size() < 2) continue;
      const std::uint8_t cmd = buffer_[1];
      if (cmd < 0x80) {
        out.push_back({cmd, {}});
        buffer_.clear();
        continue;
      }
      if (buffer_.size() < 3 || buffer_.size() < 4u + buffer_[2]) continue;
      std::uint8_t sum = 0;
      for (std::size_t k = 0; k + 1 < buffer_.size(); ++k) sum ^= buffer_[k];
      if (sum == buffer_.back())
        out.push_back({cmd, Bytes(buffer_.begin() + 3, buffer_.end() - 1)});
      buffer_.clear();  // a request with a bad checksum is ignored, as the device does
    }
    return out;
  }

 private:
  Bytes buffer_;
};

void append(Bytes& out, const Bytes& b) {
  out.insert(out.end(), b.begin(), b.end());
}

class Emulator {
 public:
  Emulator(const std::vector<msg::LaserScan>& scans, const RplidarEmulatorSettings& s,
           const Progress& progress)
      : s_(s),
        progress_(progress),
        samples_(flatten(scans, s.duration)),
        rng_(12),
        health_(s.healthStatus) {
    if (!scans.empty() && scans.front().scanTime > 0) {
      report_.samplesPerScan = static_cast<double>(rplidarSamplesOf(scans.front()).size());
      report_.samplesPerSecond = report_.samplesPerScan / scans.front().scanTime;
    }
  }

  Result<RplidarEmulatorReport> run() {
    start_ = Clock::now();
    auto last = start_;
    while (!stopped() && cursor_ < samples_.size()) {
      const double t = now();
      credit_ = std::min(
          credit_ + std::chrono::duration<double>(Clock::now() - last).count() * bytesPerSecond(),
          512.0);
      last = Clock::now();
      if (inFaultWindow(t, s_.closeAt, s_.closeFor)) {
        unplug();
        skipDue(t);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (!pty_) TRAVERSE_TRY(plugIn());
      const bool silent = inFaultWindow(t, s_.silentAt, s_.silentFor);
      TRAVERSE_TRY(serveRequests(silent));
      if (silent) {
        skipDue(t);
        out_.clear();
      } else {
        sendDue(t);
      }
      flush();
      if (cursor_ % 256 == 0)
        progress_.report(static_cast<double>(cursor_) / samples_.size(), "sending scans");
    }
    unplug();
    report_.seconds = now();
    return report_;
  }

 private:
  enum class Mode { Idle, Scan, Express };

  bool stopped() const { return (s_.stop && s_.stop()) || progress_.cancelled(); }
  double now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double bytesPerSecond() const { return s_.baud / 10.0; }

  Status plugIn() {
    auto p = openPty(s_.link);
    if (!p) return p.error();
    pty_ = std::move(*p);
    ++report_.ptys;
    mode_ = Mode::Idle;
    if (s_.ready) s_.ready(s_.link.empty() ? pty_->path : s_.link);
    return {};
  }

  void unplug() {
    if (!pty_) return;
    pty_.reset();  // the driver's reads now fail: the line hung up
    removePtyLink(s_.link);
    mode_ = Mode::Idle;
    out_.clear();
  }

  void skipDue(double t) {  // the scanner turns on while nothing is sent
    while (cursor_ < samples_.size() && samples_[cursor_].due <= t) ++cursor_;
    batch_.clear();
    whole_ = false;
  }

  Status serveRequests(bool silent) {
    pollfd p{pty_->master.get(), POLLIN, 0};
    if (::poll(&p, 1, 2) <= 0 || !(p.revents & POLLIN)) return {};
    std::uint8_t buffer[256];
    const ssize_t n = ::read(pty_->master.get(), buffer, sizeof buffer);
    if (n <= 0) return {};
    if (silent) return {};  // a stalled device hears nothing
    for (const auto& r : requests_.feed(buffer, static_cast<std::size_t>(n))) answer(r);
    return {};
  }

  void answer(const RequestReader::Request& r) {
    ++report_.commands;  // an unknown one is ignored, as the A1 does
    whole_ = false;      // a revolution counts only if sent whole in one mode
    switch (static_cast<RplidarCommand>(r.command)) {
      case RplidarCommand::Stop:
        mode_ = Mode::Idle;
        break;
      case RplidarCommand::Reset:
        mode_ = Mode::Idle;
        ++report_.resets;
        if (health_ == 2) health_ = 0;  // the reset clears a hardware error
        out_.clear();
        append(out_, Bytes{'R', 'P', ' ', 'L', 'I', 'D', 'A', 'R', ' ', 'S', 'y', 's', 't', 'e',
                           'm', '.', '\r', '\n'});
        break;
      case RplidarCommand::Scan:
      case RplidarCommand::ForceScan:
        append(out_, sensors::rplidarDescriptor(5, true, RplidarType::ScanNode));
        mode_ = Mode::Scan;
        break;
      case RplidarCommand::ExpressScan:
        append(out_, sensors::rplidarDescriptor(sensors::kRplidarCapsuleSize, true,
                                                RplidarType::ExpressCapsule));
        mode_ = Mode::Express;
        batch_.clear();
        firstCapsule_ = true;
        break;
      case RplidarCommand::GetInfo: {
        mode_ = Mode::Idle;
        append(out_, sensors::rplidarDescriptor(20, false, RplidarType::Info));
        append(out_, Bytes{0x18, 29,  1,   7,   'T', 'R', 'A', 'V', 'E', 'R',
                           'S',  'E', '-', 'E', 'M', 'U', '-', 'A', '1', 0});
        break;
      }
      case RplidarCommand::GetHealth:
        mode_ = Mode::Idle;
        ++report_.healthReplies;
        append(out_, sensors::rplidarDescriptor(3, false, RplidarType::Health));
        append(out_, Bytes{health_, static_cast<std::uint8_t>(health_ ? s_.healthError : 0),
                           static_cast<std::uint8_t>(health_ ? s_.healthError >> 8 : 0)});
        break;
      case RplidarCommand::GetSampleRate: {
        mode_ = Mode::Idle;
        const auto us = static_cast<std::uint16_t>(
            report_.samplesPerSecond > 0 ? std::lround(1e6 / report_.samplesPerSecond) : 500);
        append(out_, sensors::rplidarDescriptor(4, false, RplidarType::SampleRate));
        append(out_, Bytes{static_cast<std::uint8_t>(us), static_cast<std::uint8_t>(us >> 8),
                           static_cast<std::uint8_t>(us), static_cast<std::uint8_t>(us >> 8)});
        break;
      }
      default:
        break;
    }
  }

  bool damageNext() { return s_.badEvery > 0 && ++sentUnits_ % s_.badEvery == 0; }

  void sendDue(double t) {
    while (cursor_ < samples_.size() && samples_[cursor_].due <= t) {
      const Sample& sample = samples_[cursor_];
      if (sample.node.start) whole_ = mode_ != Mode::Idle;
      if (mode_ == Mode::Scan) {
        std::uint8_t b[5];
        sensors::encodeRplidarNode(sample.node, b);
        if (damageNext()) {
          b[1] &= 0xFE;  // the check bit lost
          ++report_.damaged;
        }
        out_.insert(out_.end(), b, b + 5);
        ++report_.samplesSent;
      } else if (mode_ == Mode::Express) {
        batch_.push_back(sample.node);
        // A capsule goes out when its 32 samples are measured; the next capsule's start
        // angle is the next sample's (the device knows where it is turning to).
        if (batch_.size() == 32 && cursor_ + 1 < samples_.size()) {
          auto c = sensors::rplidarCapsuleFor(batch_.data(), samples_[cursor_ + 1].node.angleDeg,
                                              firstCapsule_);
          firstCapsule_ = false;
          std::uint8_t b[sensors::kRplidarCapsuleSize];
          sensors::encodeRplidarCapsule(c, b);
          if (damageNext()) {
            b[0] ^= 0x01;  // a checksum nibble broken
            ++report_.damaged;
          }
          out_.insert(out_.end(), b, b + sizeof b);
          ++report_.capsulesSent;
          report_.samplesSent += 32;
          batch_.clear();
        }
      }
      if (sample.lastOfScan && mode_ != Mode::Idle && whole_) {
        ++report_.scansSent;
        if (s_.garbageEvery > 0 && report_.scansSent % s_.garbageEvery == 0) {
          std::uniform_int_distribution<int> byte(0, 255);
          for (int k = 0; k < 37; ++k) out_.push_back(static_cast<std::uint8_t>(byte(rng_)));
          report_.garbageBytes += 37;
        }
      }
      if (mode_ != Mode::Idle) {
        report_.worstLateness =
            std::max(report_.worstLateness,
                     t - sample.due + static_cast<double>(out_.size()) / bytesPerSecond());
      }
      ++cursor_;
    }
  }

  // Writes what the line's pace allows; what the host's buffer cannot take is lost, as a
  // real device does not wait for its reader.
  void flush() {
    if (!pty_) return;
    const PacedWrite w = writePaced(*pty_, out_, credit_);
    report_.bytesSent += w.sent;
    report_.droppedBytes += w.dropped;
  }

  const RplidarEmulatorSettings& s_;
  const Progress& progress_;
  std::vector<Sample> samples_;
  std::mt19937 rng_;
  std::uint8_t health_ = 0;  // what GET_HEALTH says
  RplidarEmulatorReport report_;
  Clock::time_point start_;
  std::optional<Pty> pty_;
  RequestReader requests_;
  Mode mode_ = Mode::Idle;
  bool whole_ = false;  // every sample of the revolution in progress was sent
  std::vector<RplidarNode> batch_;
  bool firstCapsule_ = false;
  std::size_t cursor_ = 0, sentUnits_ = 0;
  double credit_ = 0.0;  // [bytes] the line may carry now
  Bytes out_;
};

}  // namespace

std::vector<RplidarNode> rplidarSamplesOf(const msg::LaserScan& scan) {
  std::vector<RplidarNode> out;
  out.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double ccw =
        (scan.angleMin + static_cast<double>(i) * scan.angleIncrement) * 180.0 / M_PI;
    RplidarNode n;
    n.angleDeg = sensors::rplidarAngleQ6(-ccw) / 64.0;
    const float r = scan.ranges[i];
    const bool hit = std::isfinite(r) && r >= scan.rangeMin && r <= scan.rangeMax;
    n.distanceMm = hit ? static_cast<double>(r) * 1000.0 : 0.0;
    n.quality = hit ? 47 : 0;
    out.push_back(n);
  }
  std::stable_sort(out.begin(), out.end(), [](const RplidarNode& a, const RplidarNode& b) {
    return a.angleDeg < b.angleDeg;
  });
  if (!out.empty()) out.front().start = true;
  return out;
}

Status RplidarEmulatorSettings::validate() const {
  if (!(baud >= 1200 && baud <= 1000000))
    return Error::invalid("the baud rate must be 1200 .. 1000000");
  TRAVERSE_TRY(checkFaultWindow(silentAt, silentFor, "a silence"));
  TRAVERSE_TRY(checkFaultWindow(closeAt, closeFor, "a closed line"));
  if (!(duration >= 0)) return Error::invalid("the duration must be >= 0 s");
  if (healthStatus > 2) return Error::invalid("the health status is 0, 1 or 2");
  return {};
}

Result<RplidarEmulatorReport> runRplidarEmulator(const std::vector<msg::LaserScan>& scans,
                                                 const RplidarEmulatorSettings& settings,
                                                 const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  Emulator e(scans, settings, progress);
  return e.run();
}

}  // namespace traverse::devices
