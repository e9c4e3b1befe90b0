#include "devices/HokuyoEmulator.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "devices/FaultWindow.hpp"
#include "devices/Tcp.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sensors/Scip2.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using sensors::scipEncode;
using sensors::scipLine;

std::string reply(const std::string& echo, const std::string& status,
                  const std::vector<std::string>& lines = {}, bool keyValue = false) {
  std::string out = echo + "\n" + scipLine(status) + "\n";
  for (const auto& l : lines) out += scipLine(l, keyValue) + "\n";
  return out + "\n";
}

std::string number(int v, int width) {
  std::string s = std::to_string(v);
  return std::string(static_cast<std::size_t>(std::max(0, width - static_cast<int>(s.size()))), '0') + s;
}

// One scan reply of `echo` with status `status` (GD: "00", MD/ME: "99").
std::string scanReply(const std::string& echo, const std::string& status, std::uint32_t stamp,
                      const msg::LaserScan& scan, int start, int end, bool intensity, bool broken) {
  std::string data;
  for (int i = start; i <= end; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const float r = k < scan.ranges.size() ? scan.ranges[k] : std::numeric_limits<float>::infinity();
    data += scipEncode(scipRange(r, scan.rangeMin, scan.rangeMax), 3);
    if (intensity) {
      const float v = k < scan.intensities.size() ? scan.intensities[k] : 0.0f;
      data += scipEncode(static_cast<std::uint32_t>(std::max(0.0f, v)), 3);
    }
  }
  std::string out = echo + "\n" + scipLine(status) + "\n" + scipLine(scipEncode(stamp & 0xFFFFFF, 4)) + "\n";
  for (std::size_t i = 0; i < data.size(); i += 64) {
    std::string line = scipLine(data.substr(i, 64));
    if (broken && i == 0) line.back() = static_cast<char>(((line.back() - 0x30 + 1) & 0x3F) + 0x30);
    out += line + "\n";
  }
  return out + "\n";
}

struct Continuous {
  bool active = false;
  std::string command;  // "MD" or "ME"
  int start = 0, end = 1080, cluster = 1, interval = 0, left = 0;
  bool endless = true;  // requested with a count of 00
};

}  // namespace

std::uint32_t scipRange(float range, float rangeMin, float rangeMax) {
  if (!std::isfinite(range) || range < rangeMin || range > rangeMax) return 1;
  return static_cast<std::uint32_t>(std::lround(range * 1000.0f));
}

Result<std::vector<msg::LaserScan>> loadLaserScans(const std::string& path, const std::string& topic) {
  auto bag = BagReader::open(path);
  if (!bag) return bag.error();
  const auto& type = ros::typeInfo<msg::LaserScan>().type;
  BagQuery q;
  for (const auto& t : bag->info().topics) {
    if (t.type == type && (topic.empty() || t.topic == topic)) q.topics.insert(t.topic);
  }
  if (q.topics.empty()) return Error::format(path + " has no " + type + " topic " + topic);
  if (q.topics.size() > 1) {
    return Error::invalid(path + " has several LaserScan topics: choose one with --topic");
  }
  std::vector<msg::LaserScan> out;
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    auto s = ros::decode<msg::LaserScan>(m.data, m.size);
    if (!s) return s.error();
    out.push_back(std::move(*s));
    return {};
  });
  if (!st) return st.error();
  if (out.empty()) return Error::format(path + " holds no scans");
  return out;
}

Status HokuyoEmulatorSettings::validate() const {
  if (!isLoopback(at.host)) return Error::invalid("the emulator listens on 127.0.0.1 only");
  TRAVERSE_TRY(checkFaultWindow(silentAt, silentFor, "a silence"));
  TRAVERSE_TRY(checkFaultWindow(closeAt, closeFor, "a closed link"));
  if (!(duration >= 0)) return Error::invalid("the duration must be >= 0 s");
  return {};
}

Result<HokuyoEmulatorReport> runHokuyoEmulator(const std::vector<msg::LaserScan>& scans,
                                               const HokuyoEmulatorSettings& s,
                                               const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  auto server = TcpServer::listen(s.at);
  if (!server) return server.error();
  if (s.ready) s.ready(server->port());
  HokuyoEmulatorReport report;
  if (scans.empty()) return report;
  const auto start = Clock::now();
  const double first = scans.front().header.stamp.toSec();
  auto sensorMs = [&] {
    return static_cast<std::uint32_t>(
        s.clockStartMs + std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count());
  };
  auto stopped = [&] { return (s.stop && s.stop()) || progress.cancelled(); };
  std::size_t next = 0;  // the next scan of the recording, by time (repeat: of all plays)
  const std::size_t total = scans.size();
  // With `repeat`, play k of the recording starts one scan period after play k-1's last scan.
  const double span = scans.back().header.stamp.toSec() - first;
  const double play = span + (total > 1 ? span / static_cast<double>(total - 1) : 0.025);
  auto scanAt = [&](std::size_t k) -> const msg::LaserScan& { return scans[k % total]; };
  auto timeOf = [&](std::size_t k) {  // [s] since the first scan
    return static_cast<double>(k / total) * play + (scanAt(k).header.stamp.toSec() - first);
  };
  auto due = [&](std::size_t k) {
    return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeOf(k)));
  };
  auto over = [&] {
    return (!s.repeat && next >= total) || (s.duration > 0 && timeOf(next) > s.duration);
  };
  // The link is closed while the recording's time is inside [closeAt, closeAt + closeFor).
  auto closed = [&] {
    const double now = std::chrono::duration<double>(Clock::now() - start).count();
    return inFaultWindow(now, s.closeAt, s.closeFor);
  };
  while (!stopped() && !over()) {
    auto accepted = server->accept(100);
    if (!accepted) return accepted.error();
    if (!accepted->open()) {  // no client: the recording's time runs on, as a sensor's does
      while (!over() && Clock::now() >= due(next)) ++next;
      continue;
    }
    TcpStream client = std::move(*accepted);
    if (closed()) {  // unplugged: hang up at once; the recording's time runs on
      ++report.refused;
      while (!over() && Clock::now() >= due(next)) ++next;
      continue;
    }
    ++report.clients;
    Continuous md;
    bool laserOn = false, timeMode = false;
    std::string line;
    std::uint8_t buffer[512];
    bool alive = true;
    while (alive && !stopped() && !over()) {
      if (closed()) break;  // unplugged mid-session
      auto n = client.read(buffer, sizeof buffer, 2);
      if (!n) break;  // the client closed
      for (std::size_t i = 0; i < *n; ++i) {
        const char ch = static_cast<char>(buffer[i]);
        if (ch == '\r') continue;
        if (ch != '\n') {
          if (line.size() < 64) line += ch;
          continue;
        }
        const std::string cmd = line;
        line.clear();
        if (cmd.empty()) continue;
        ++report.commands;
        std::string out;
        if (cmd == "SCIP2.0") {
          out = reply(cmd, "0E");  // already in SCIP 2.0
        } else if (cmd == "VV") {
          out = reply(cmd, "00", {"VEND:Hokuyo Automatic Co.,Ltd.", "PROD:SOKUIKI Sensor TOP-URG UTM-30LX",
                                  "FIRM:1.19.02(Traverse emulator)", "PROT:SCIP 2.0", "SERI:TRV00001"}, true);
        } else if (cmd == "PP") {
          out = reply(cmd, "00", {"MODL:UTM-30LX", "DMIN:23", "DMAX:60000", "ARES:1440", "AMIN:0",
                                  "AMAX:1080", "AFRT:540", "SCAN:2400"}, true);
        } else if (cmd == "II") {
          out = reply(cmd, "00", {"MODL:UTM-30LX", std::string("LASR:") + (laserOn ? "ON" : "OFF"),
                                  "SCSP:Initial(2400[rpm])", "MESM:Measuring by Normal Mode",
                                  "SBPS:Ethernet 100[Mbps]", "TIME:" + scipEncode(sensorMs() & 0xFFFFFF, 4),
                                  "STAT:Stable 000 no error."}, true);
        } else if (cmd == "BM") {
          out = reply(cmd, laserOn ? "02" : "00");
          laserOn = true;
        } else if (cmd == "QT") {
          md.active = false;
          laserOn = false;
          out = reply(cmd, "00");
        } else if (cmd == "RS" || cmd == "RB") {
          md.active = false;
          laserOn = false;
          timeMode = false;
          out = reply(cmd, "00");
        } else if (cmd == "TM0" || cmd == "TM2") {
          timeMode = cmd == "TM0";
          md.active = false;
          out = reply(cmd, "00");
        } else if (cmd == "TM1") {
          out = timeMode ? reply(cmd, "00", {scipEncode(sensorMs() & 0xFFFFFF, 4)}) : reply(cmd, "01");
        } else if ((cmd.rfind("MD", 0) == 0 || cmd.rfind("ME", 0) == 0 || cmd.rfind("GD", 0) == 0) &&
                   cmd.size() >= 12) {
          Continuous c;
          c.command = cmd.substr(0, 2);
          try {
            c.start = std::stoi(cmd.substr(2, 4));
            c.end = std::stoi(cmd.substr(6, 4));
            c.cluster = std::stoi(cmd.substr(10, 2));
            if (c.command != "GD") {
              c.interval = std::stoi(cmd.substr(12, 1));
              c.left = std::stoi(cmd.substr(13, 2));
              c.endless = c.left == 0;
            }
          } catch (...) {
            out = reply(cmd, "02");
          }
          if (out.empty() && (c.start > c.end || c.end > 1080 || c.cluster != 1)) {
            out = reply(cmd, "04");  // this emulator serves cluster 1 within 0..1080
          }
          if (out.empty() && c.command == "GD") {
            out = laserOn ? scanReply(cmd, "00", sensorMs(), scanAt(s.repeat ? next : std::min(next, total - 1)),
                                      c.start, c.end, false, false)
                          : reply(cmd, "10");  // the laser is off
          } else if (out.empty()) {
            laserOn = true;
            c.active = true;
            md = c;
            out = reply(cmd, "00");
          }
        } else {
          out = reply(cmd, "0E");  // unknown command
        }
        if (!client.write(out).ok()) alive = false;
      }
      // Scans fall due on the recording's clock whether or not MD is running.
      while (alive && !over() && Clock::now() >= due(next)) {
        const double at = timeOf(next);
        const bool silent = inFaultWindow(at, s.silentAt, s.silentFor);
        if (md.active && silent) ++report.silenced;
        if (md.active && !silent) {
          const bool broken = s.badChecksumEvery > 0 && (report.scansSent + 1) % s.badChecksumEvery == 0;
          if (md.left > 0) --md.left;
          const std::string echo = md.command + number(md.start, 4) + number(md.end, 4) +
                                   number(md.cluster, 2) + std::to_string(md.interval) + number(md.left, 2);
          // Stamped with the scan's own time on the sensor's clock, not the send time.
          const auto stamp = static_cast<std::uint32_t>(s.clockStartMs + std::llround(at * 1000.0));
          if (!client.write(scanReply(echo, "99", stamp, scanAt(next), md.start, md.end,
                                      md.command == "ME", broken)).ok()) {
            alive = false;
          }
          ++report.scansSent;
          if (broken) ++report.badChecksums;
          if (!md.endless && md.left == 0) md.active = false;  // the requested scans are sent
        }
        ++next;
      }
      if (next % 40 == 0) progress.report(static_cast<double>(next % total) / total, "sending scans");
    }
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace traverse::devices
