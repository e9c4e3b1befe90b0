#include "devices/RplidarDriver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>
#include <thread>

#include "sensors/Rplidar.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using sensors::RplidarCommand;
using sensors::RplidarNode;
using sensors::RplidarType;

}  // namespace

// One open line: requests out, the parser's responses and scans in.
struct RplidarDriver::Line {
  SerialPort port;
  sensors::RplidarParser parser;
  std::vector<std::vector<RplidarNode>> scans;  // completed, not yet taken
  std::uint8_t buffer[4096];
  bool failed = false;

  // Reads for up to `ms`; false when the line hung up. Sets `got` to the byte count.
  bool pump(int ms, std::size_t& got, std::vector<sensors::RplidarResponse>* responses) {
    auto n = port.read(buffer, sizeof buffer, ms);
    if (!n) {
      failed = true;
      return false;
    }
    got = *n;
    auto out = parser.feed(buffer, *n);
    for (auto& s : out.scans) scans.push_back(std::move(s));
    if (responses) {
      for (auto& r : out.responses) responses->push_back(std::move(r));
    }
    return true;
  }

  // The reply of `type` to `command`, within `seconds`; nullopt on a timeout or a hang-up.
  std::optional<sensors::RplidarResponse> ask(RplidarCommand command, RplidarType type,
                                              double seconds, const std::atomic<bool>& running) {
    if (!port.write(sensors::rplidarRequest(command)).ok()) {
      failed = true;
      return std::nullopt;
    }
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(seconds));
    std::vector<sensors::RplidarResponse> responses;
    while (running && Clock::now() < until) {
      std::size_t got = 0;
      if (!pump(20, got, &responses)) return std::nullopt;
      for (auto& r : responses) {
        if (r.type == type) return r;
      }
      responses.clear();
    }
    return std::nullopt;
  }

  // STOP, a pause for the device to fall silent, and a clean parser.
  void quiet() {
    (void)port.write(sensors::rplidarRequest(RplidarCommand::Stop));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    port.discardInput();
    parser = sensors::RplidarParser{};
    scans.clear();
  }
};

namespace {

std::string hex(int v) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", v);
  return text;
}

}  // namespace

TimedLaserScan RplidarDriver::toLaserScan(const std::vector<RplidarNode>& nodes, double stamp,
                                          double period, std::uint32_t seq, double arrival) const {
  const int beams = settings_.beams;
  const double inc = 2 * M_PI / beams, incDeg = 360.0 / beams;
  TimedLaserScan out;
  out.arrival = arrival;
  auto& m = out.scan;
  const double scanTime = static_cast<double>(nodes.size()) * period;
  m.header.seq = seq;
  m.header.stamp = msg::Time::fromSec(stamp);
  m.header.frameId = settings_.frameId;
  m.angleMin = static_cast<float>(-M_PI);
  m.angleMax = static_cast<float>(-M_PI + (beams - 1) * inc);
  m.angleIncrement = static_cast<float>(inc);
  m.scanTime = static_cast<float>(scanTime);
  m.timeIncrement = static_cast<float>(scanTime / beams);
  m.rangeMin = static_cast<float>(settings_.rangeMin);
  m.rangeMax = static_cast<float>(settings_.rangeMax);
  m.ranges.assign(static_cast<std::size_t>(beams), std::numeric_limits<float>::infinity());
  m.intensities.assign(static_cast<std::size_t>(beams), 0.0f);
  std::vector<bool> filled(static_cast<std::size_t>(beams), false);
  for (const auto& n : nodes) {
    if (n.distanceMm <= 0) continue;
    // Clockwise θ is counter-clockwise -θ; beam i lies at -180 + i * inc degrees.
    long i = std::lround((180.0 - n.angleDeg) / incDeg) % beams;
    if (i < 0) i += beams;
    const auto k = static_cast<std::size_t>(i);
    if (filled[k]) continue;
    filled[k] = true;
    m.ranges[k] = static_cast<float>(n.distanceMm * 1e-3);
    m.intensities[k] = n.quality;
  }
  return out;
}

RplidarDriver::RplidarDriver(RplidarDriverSettings settings)
    : settings_(std::move(settings)), queue_(settings_.queueCapacity) {}
RplidarDriver::~RplidarDriver() {
  stop();
}

void RplidarDriver::start() {
  thread_.start([this] { session(); }, std::chrono::milliseconds(200));
}

void RplidarDriver::stop() { thread_.stop(); }

std::string RplidarDriver::device() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return device_;
}

void RplidarDriver::report(RplidarEvent e) {
  e.time = wallNow();
  events_.push(std::move(e));
}

void RplidarDriver::session() {
  auto opened = SerialPort::open(settings_.port, settings_.baud);
  if (!opened) return;  // unplugged: tried again
  Line line{std::move(*opened), {}, {}, {}, false};
  ++sessions_;
  auto motor = settings_.motor ? settings_.motor(line.port) : std::make_unique<DtrMotor>(line.port);
  if (auto st = motor->setMotor(true); !st.ok() && !motorReported_) {
    motorReported_ = true;
    report({"motor", st.error().message});
  }
  line.quiet();
  if (auto periodUs = prepare(line)) stream(line, *periodUs * 1e-6);
  if (!line.failed) (void)line.port.write(sensors::rplidarRequest(RplidarCommand::Stop));
  (void)motor->setMotor(false);  // on a line that hung up this is all that can be done
}

std::optional<double> RplidarDriver::prepare(Line& line) {
  const double wait = settings_.replySeconds;
  auto askHealth = [&]() -> Result<sensors::RplidarHealth> {
    auto r = line.ask(RplidarCommand::GetHealth, RplidarType::Health, wait, thread_.running());
    if (!r) return Error::io("no reply to GET_HEALTH");
    return sensors::decodeRplidarHealth(*r);
  };
  auto h = askHealth();
  if (!h) return std::nullopt;  // silent or hung up: tried again
  if (h->status == 1) {
    report({"health_warning", "GET_HEALTH: warning, scanning on", 1, h->errorCode});
  }
  if (h->status == 2) {
    report({"health_error", "GET_HEALTH: error, resetting the device", 2, h->errorCode});
    (void)line.port.write(sensors::rplidarRequest(RplidarCommand::Reset));
    ++resets_;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the boot banner
    line.quiet();
    h = askHealth();
    if (!h) return std::nullopt;
    report({"reset",
            h->status == 2 ? "still in error after RESET: retrying" : "healthy after RESET",
            h->status, h->errorCode});
    if (h->status == 2) return std::nullopt;
  }
  if (auto r = line.ask(RplidarCommand::GetInfo, RplidarType::Info, wait, thread_.running())) {
    if (auto info = sensors::decodeRplidarInfo(*r)) {
      std::lock_guard<std::mutex> lock(mutex_);
      device_ = "model " + hex(info->model) + ", firmware " + std::to_string(info->firmwareMajor) +
                "." + std::to_string(info->firmwareMinor) + ", hardware " +
                std::to_string(info->hardware) + ", serial " + info->serial;
    }
  } else if (line.failed) {
    return std::nullopt;
  }
  double periodUs = 500.0;  // the A1's nominal 2 kHz until the device says
  if (auto r = line.ask(RplidarCommand::GetSampleRate, RplidarType::SampleRate, wait, thread_.running())) {
    if (auto rate = sensors::decodeRplidarSampleRate(*r)) {
      periodUs = settings_.express ? rate->expressUs : rate->standardUs;
    }
  } else if (line.failed) {
    return std::nullopt;
  }
  const auto request = settings_.express
                           ? sensors::rplidarRequest(RplidarCommand::ExpressScan, {0, 0, 0, 0, 0})
                           : sensors::rplidarRequest(RplidarCommand::Scan);
  if (!line.port.write(request).ok()) return std::nullopt;
  return periodUs;
}

void RplidarDriver::stream(Line& line, double period) {
  // The samples come at the ranging core's fixed period, so sample n was measured at
  // t0 + n * period. Each read gives t0 <= arrival - n_last * period (a read is only ever
  // late); the least of these over the last 10 s is t0, free of scheduling delays.
  // Express samples are decoded a capsule after they are sent: 32 more are on the wire.
  const double lag = settings_.express ? 32.0 : 0.0;
  std::deque<std::pair<double, double>> bounds;  // (arrival, t0 bound)
  bool firstExpress = settings_.express;
  std::uint32_t seq = 0;
  auto lastByte = Clock::now();
  std::size_t seenBad = 0, seenCapsules = 0, seenSkipped = 0;
  while (thread_.running()) {
    std::size_t got = 0;
    if (!line.pump(20, got, nullptr)) break;  // hung up: reopen
    const double arrival = wallNow();
    if (got > 0) {
      lastByte = Clock::now();
      const double decoded = static_cast<double>(line.parser.nodes());
      if (decoded > 0) {
        const double bound = arrival - (decoded - 1 + lag) * period;
        // A sliding minimum: the front is the least bound of the window.
        while (!bounds.empty() && bounds.back().second >= bound) bounds.pop_back();
        bounds.emplace_back(arrival, bound);
        while (arrival - bounds.front().first > 10.0) bounds.pop_front();
      }
    }
    if (std::chrono::duration<double>(Clock::now() - lastByte).count() > settings_.silenceSeconds)
      break;
    badNodes_ += line.parser.badNodes() - seenBad;
    badCapsules_ += line.parser.badCapsules() - seenCapsules;
    skipped_ += line.parser.skippedBytes() - seenSkipped;
    seenBad = line.parser.badNodes();
    seenCapsules = line.parser.badCapsules();
    seenSkipped = line.parser.skippedBytes();
    // The index of each completed scan's first sample, counted back from the scan in progress.
    std::vector<std::size_t> firsts(line.scans.size());
    std::size_t next = line.parser.nodes() - line.parser.pendingNodes();
    for (std::size_t k = line.scans.size(); k-- > 0;) {
      next -= std::min(next, line.scans[k].size());
      firsts[k] = next;
    }
    const double t0 = bounds.empty() ? arrival : bounds.front().second;
    for (std::size_t k = 0; k < line.scans.size(); ++k) {
      if (firstExpress) {  // begun wherever the capsules began
        firstExpress = false;
        continue;
      }
      queue_.push(toLaserScan(line.scans[k], t0 + static_cast<double>(firsts[k]) * period, period,
                              seq++, arrival));
      ++scans_;
    }
    line.scans.clear();
  }
}

}  // namespace traverse::devices
