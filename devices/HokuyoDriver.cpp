#include "devices/HokuyoDriver.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "devices/Tcp.hpp"
#include "sensors/Scip2.hpp"

namespace traverse::devices {
namespace {

constexpr double kWrapMs = 16777216.0;  // 2^24

}  // namespace

HokuyoDriver::HokuyoDriver(HokuyoDriverSettings settings)
    : settings_(std::move(settings)), queue_(settings_.queueCapacity) {}
HokuyoDriver::~HokuyoDriver() { stop(); }

void HokuyoDriver::start() {
  thread_.start([this] { session(); }, std::chrono::milliseconds(500));
}

void HokuyoDriver::stop() { thread_.stop(); }

void HokuyoDriver::session() {
  auto stream = TcpStream::connect(settings_.at, 500);
  if (!stream) return;
  TcpStream s = std::move(*stream);
  ++connections_;
  sensors::ScipParser parser;
  std::uint8_t buffer[8192];
  // Waits for the reply to `command` (up to 1 s); nullopt when the link fails.
  std::vector<sensors::ScipReply> early;
  auto ask = [&](const std::string& command) -> std::optional<sensors::ScipReply> {
    if (!s.write(command + "\n").ok()) return std::nullopt;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (thread_.running() && std::chrono::steady_clock::now() < until) {
      auto n = s.read(buffer, sizeof buffer, 20);
      if (!n) return std::nullopt;
      for (auto& r : parser.feed(buffer, *n)) {
        if (r.echo == command) return r;
      }
    }
    return std::nullopt;
  };
  std::map<std::string, std::string> pp;
  if (auto r = ask("PP")) {
    if (auto kv = sensors::scipKeyValues(*r)) pp = *kv;
  } else {
    return;
  }
  auto param = [&](const char* key, double fallback) {
    auto it = pp.find(key);
    return it == pp.end() ? fallback : std::atof(it->second.c_str());
  };
  const double ares = param("ARES", 1440), afrt = param("AFRT", 540);
  const double amin = param("AMIN", 0), amax = param("AMAX", 1080);
  const double scanPeriod = 60.0 / std::max(1.0, param("SCAN", 2400));
  const double dmin = param("DMIN", 23) * 1e-3, dmax = param("DMAX", 60000) * 1e-3;
  // TM: the round trip with the least delay gives the offset.
  if (!ask("TM0")) return;
  double best = 1e9, offset = 0;
  for (int i = 0; i < 5; ++i) {
    const double sent = wallNow();
    auto r = ask("TM1");
    const double got = wallNow();
    if (!r) return;
    auto t = sensors::decodeTime(*r);
    if (t && got - sent < best) {
      best = got - sent;
      offset = 0.5 * (sent + got) - *t * 1e-3;
    }
  }
  if (!ask("TM2")) return;
  offset_ = offset;
  roundTrip_ = best;
  const int first = static_cast<int>(amin), last = static_cast<int>(amax);
  char md[32];
  std::snprintf(md, sizeof md, "MD%04d%04d01000", first, last);
  if (!ask(md)) return;
  const double step = 2.0 * M_PI / ares;
  double lastMs = -1, wraps = 0;
  std::uint32_t seq = 0;
  std::size_t seenErrors = parser.checksumErrors();
  while (thread_.running()) {
    auto n = s.read(buffer, sizeof buffer, 50);
    if (!n) break;  // closed: reconnect
    for (auto& r : parser.feed(buffer, *n)) {
      if (r.echo.rfind("MD", 0) != 0) continue;
      if (parser.checksumErrors() > seenErrors) {
        checksumErrors_ += parser.checksumErrors() - seenErrors;
        seenErrors = parser.checksumErrors();
      }
      auto scan = sensors::decodeScan(r);
      if (!scan) continue;  // a bad checksum (counted above) or the MD acknowledgement
      double ms = scan->timestamp;
      if (lastMs >= 0 && ms + wraps * kWrapMs < lastMs - kWrapMs / 2) wraps += 1;
      ms += wraps * kWrapMs;
      lastMs = ms;
      HokuyoScan out;
      out.arrival = wallNow();
      auto& m = out.scan;
      m.header.seq = seq++;
      m.header.stamp = msg::Time::fromSec(offset + ms * 1e-3);
      m.header.frameId = settings_.frameId;
      m.angleMin = static_cast<float>((scan->startStep - afrt) * step);
      m.angleMax = static_cast<float>((scan->endStep - afrt) * step);
      m.angleIncrement = static_cast<float>(step);
      m.scanTime = static_cast<float>(scanPeriod);
      m.timeIncrement = static_cast<float>(scanPeriod / ares);
      m.rangeMin = static_cast<float>(dmin);
      m.rangeMax = static_cast<float>(dmax);
      m.ranges.reserve(scan->ranges.size());
      for (auto v : scan->ranges) {
        m.ranges.push_back(v < 23 ? std::numeric_limits<float>::infinity()
                                  : static_cast<float>(v * 1e-3));
      }
      ++scans_;
      queue_.push(std::move(out));
    }
  }
}

}  // namespace traverse::devices
