#include "devices/PanTiltDriver.hpp"

#include <chrono>
#include <vector>

#include "core/PointCloud.hpp"
#include "devices/PanTiltEmulator.hpp"  // panTiltPosition
#include "io/messages/PointCloudConversion.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using sensors::PanTiltKind;

std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}

}  // namespace

// One open line, its parser and the station being assembled.
struct PanTiltDriver::Line {
  SerialPort port;
  sensors::PanTiltParser parser;
  std::uint8_t buffer[1024];
  bool failed = false;
  bool inStation = false;
  std::int32_t station = 0;
  double stationStamp = 0.0;
  PointCloud cloud;
  double lastAlive = 0.0, lastArm = 0.0;

  // Messages read within `ms`; sets `failed` when the line hung up.
  std::vector<sensors::PanTiltMessage> pump(int ms) {
    auto n = port.read(buffer, sizeof buffer, ms);
    if (!n) {
      failed = true;
      return {};
    }
    return parser.feed(buffer, *n);
  }
  bool send(const std::string& line) {
    failed = failed || !port.write(bytesOf(line)).ok();
    return !failed;
  }
  bool arm() {
    lastArm = wallNow();
    return send(sensors::panTiltModes(true, true)) && send(sensors::panTiltStart());
  }
};

PanTiltDriver::PanTiltDriver(PanTiltDriverSettings settings)
    : settings_(std::move(settings)), queue_(settings_.queueCapacity) {}
PanTiltDriver::~PanTiltDriver() {
  stop();
}

void PanTiltDriver::start() {
  thread_.start([this] { session(); }, std::chrono::milliseconds(200));
}

void PanTiltDriver::stop() { thread_.stop(); }

std::string PanTiltDriver::banner() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return banner_;
}

void PanTiltDriver::report(PanTiltEvent e) {
  e.time = wallNow();
  events_.push(std::move(e));
}

void PanTiltDriver::session() {
  auto opened = SerialPort::open(settings_.port, settings_.baud);
  if (!opened) return;  // unplugged: tried again
  Line line{std::move(*opened), {}, {}, false, false, 0, 0.0, {}, 0.0, 0.0};
  ++sessions_;
  line.port.discardInput();
  std::size_t seenSums = 0, seenBad = 0;
  auto count = [&] {
    badSums_ += line.parser.badChecksums() - seenSums;
    badLines_ += line.parser.badLines() - seenBad;
    seenSums = line.parser.badChecksums();
    seenBad = line.parser.badLines();
  };
  // The Uno boots after the open's reset: nothing it hears before its banner counts.
  const auto bootUntil = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(settings_.resetSeconds));
  bool ready = false;
  std::vector<sensors::PanTiltMessage> early;
  while (thread_.running() && !ready && !line.failed && Clock::now() < bootUntil) {
    for (auto& m : line.pump(20)) {
      if (m.kind == PanTiltKind::Ready) {
        ready = true;
        handle(line, m, wallNow());
      } else if (ready) {
        early.push_back(std::move(m));
      }
    }
  }
  if (!thread_.running() || line.failed) return;
  if (!ready) report({"no_banner", "no banner within the reset time: commanding it anyway"});
  if (!line.arm()) return;
  for (const auto& m : early) handle(line, m, wallNow());
  auto lastLine = Clock::now();
  while (thread_.running() && !line.failed) {
    const auto messages = line.pump(20);
    const double arrival = wallNow();
    if (!messages.empty()) lastLine = Clock::now();
    for (const auto& m : messages) handle(line, m, arrival);
    count();
    if (std::chrono::duration<double>(Clock::now() - lastLine).count() > settings_.silenceSeconds)
      break;
  }
  count();
  if (line.inStation && !line.cloud.positions.empty()) {
    report({"station_lost", "station " + std::to_string(line.station) + " cut off after " +
                                std::to_string(line.cloud.size()) + " points"});
  }
}

void PanTiltDriver::handle(Line& line, const sensors::PanTiltMessage& m, double arrival) {
  switch (m.kind) {
    case PanTiltKind::Ready: {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        banner_ = m.text;
      }
      if (line.inStation || sessions_ > 1 || line.parser.lines() > 1)
        report({"device_reset", "the scanner booted (" + m.text + ")"});
      if (line.parser.lines() > 1) line.arm();  // mid-stream: it forgot its modes
      line.inStation = false;
      break;
    }
    case PanTiltKind::Heartbeat:
      // Idle between stations: the modes and G again, once a second, in case the device
      // missed them (commands sent while it was stalled are lost).
      if (!line.inStation && arrival - line.lastArm > 1.0) line.arm();
      break;
    case PanTiltKind::StationStart:
      line.inStation = true;
      line.station = m.station;
      line.stationStamp = arrival;
      line.cloud = PointCloud{};
      break;
    case PanTiltKind::Point:
      if (!line.inStation) break;
      line.cloud.positions.push_back(panTiltPosition(m.point));
      line.cloud.intensity.push_back(static_cast<float>(m.point.strength));
      break;
    case PanTiltKind::StationEnd: {
      if (!line.inStation || m.station != line.station) break;
      line.inStation = false;
      const auto got = static_cast<std::int32_t>(line.cloud.size());
      if (m.points != got) {
        lost_ += static_cast<std::size_t>(std::max(0, m.points - got));
        report({"points_lost", "station " + std::to_string(m.station) + ": " + std::to_string(got) +
                                   " of " + std::to_string(m.points) + " points received"});
      }
      msg::Header header;
      header.seq = static_cast<std::uint32_t>(m.station);
      header.stamp = msg::Time::fromSec(line.stationStamp);
      header.frameId = settings_.frameId;
      PanTiltItem item;
      item.kind = PanTiltItem::Station;
      item.cloud = ros::toPointCloud2(line.cloud, header);
      item.arrival = arrival;
      points_ += line.cloud.size();
      ++stations_;
      queue_.push(std::move(item));
      line.send(sensors::panTiltStart());  // arm the next stop
      return;
    }
    case PanTiltKind::Odometry: {
      PanTiltItem item;
      item.kind = PanTiltItem::Odometry;
      item.packet = m.odometry.text();
      item.arrival = arrival;
      ++packets_;
      queue_.push(std::move(item));
      return;
    }
    default:
      break;
  }
  if (arrival - line.lastAlive > 0.2) {  // any line: the device is there
    line.lastAlive = arrival;
    PanTiltItem item;
    item.arrival = arrival;
    queue_.push(std::move(item));
  }
}

}  // namespace traverse::devices
