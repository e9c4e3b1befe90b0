#include "sensors/PanTilt.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace traverse::sensors {
namespace {

std::vector<std::string_view> fields(std::string_view body) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const auto comma = body.find(',', from);
    out.push_back(body.substr(from, comma == std::string_view::npos ? comma : comma - from));
    if (comma == std::string_view::npos) return out;
    from = comma + 1;
  }
}

// A whole decimal integer in [lo, hi]; no sign but '-', no spaces.
bool integer(std::string_view s, std::int32_t lo, std::int32_t hi, std::int32_t& v) {
  if (s.empty() || s.front() == '+') return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && v >= lo && v <= hi;
}

// "[-]D[.d]" in tenths: the Arduino prints its floats with one decimal.
bool tenths(std::string_view s, std::int32_t lo, std::int32_t hi, std::int32_t& v) {
  const auto dot = s.find('.');
  std::string_view whole = s.substr(0, dot);
  const bool negative = !whole.empty() && whole.front() == '-';
  if (negative) whole.remove_prefix(1);
  std::int32_t w = 0, d = 0;
  if (whole.empty() || whole.front() == '-' || !integer(whole, 0, 100000000, w)) return false;
  if (dot != std::string_view::npos) {
    const auto frac = s.substr(dot + 1);
    if (frac.size() != 1 || !integer(frac, 0, 9, d)) return false;
  }
  v = (negative ? -1 : 1) * (w * 10 + d);
  return v >= lo && v <= hi;
}

std::uint8_t checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (const char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string tenthsText(std::int32_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%s%d.%d", v < 0 ? "-" : "", std::abs(v) / 10, std::abs(v) % 10);
  return b;
}

}  // namespace

std::string PanTiltOdometry::text() const {
  return "O," + tenthsText(distanceDcm) + "," + tenthsText(angleDdeg);
}

std::optional<PanTiltMessage> decodePanTiltBody(std::string_view body) {
  if (body.empty() || body.size() > kPanTiltMaxLine) return std::nullopt;
  const auto f = fields(body);
  PanTiltMessage m;
  const std::string_view type = f[0];
  bool ok = false;
  if (type == "P" && f.size() == 5) {
    m.kind = PanTiltKind::Point;
    auto& p = m.point;
    ok = integer(f[1], 1, 4000, p.rangeCm) && integer(f[2], -18000, 18000, p.panCdeg) &&
         integer(f[3], -9000, 9000, p.tiltCdeg) && integer(f[4], 0, 255, p.strength);
  } else if (type == "O" && f.size() == 3) {
    m.kind = PanTiltKind::Odometry;
    ok = tenths(f[1], -1000000, 1000000, m.odometry.distanceDcm) &&
         tenths(f[2], -36000, 36000, m.odometry.angleDdeg);
  } else if (type == "S" && f.size() == 2) {
    m.kind = PanTiltKind::StationStart;
    ok = integer(f[1], 0, 1000000, m.station);
  } else if (type == "E" && f.size() == 3) {
    m.kind = PanTiltKind::StationEnd;
    ok = integer(f[1], 0, 1000000, m.station) && integer(f[2], 0, 1000000, m.points);
  } else if (type == "R" && f.size() >= 2) {
    m.kind = PanTiltKind::Ready;
    m.text = std::string(body.substr(2));
    ok = true;
  } else if (type == "M" && f.size() == 2) {
    m.kind = PanTiltKind::Modes;
    const auto modes = f[1];
    ok = modes == "-" || modes == "S" || modes == "O" || modes == "SO";
    m.scan = modes.find('S') != std::string_view::npos;
    m.odometryOn = modes.find('O') != std::string_view::npos;
  } else if (type == "H" && f.size() == 1) {
    m.kind = PanTiltKind::Heartbeat;
    ok = true;
  } else if (type == "G" && f.size() == 1) {
    m.kind = PanTiltKind::Start;
    ok = true;
  }
  if (!ok) return std::nullopt;
  return m;
}

std::string panTiltLine(std::string_view body) {
  char sum[8];
  std::snprintf(sum, sizeof sum, "*%02X\r\n", checksum(body));
  return std::string(body) + sum;
}

std::string encodePanTilt(const PanTiltPoint& p) {
  char b[64];
  std::snprintf(b, sizeof b, "P,%d,%d,%d,%d", p.rangeCm, p.panCdeg, p.tiltCdeg, p.strength);
  return panTiltLine(b);
}

std::string encodePanTilt(const PanTiltOdometry& o) {
  return panTiltLine(o.text());
}

std::string panTiltStationStart(std::int32_t station) {
  return panTiltLine("S," + std::to_string(station));
}

std::string panTiltStationEnd(std::int32_t station, std::int32_t points) {
  return panTiltLine("E," + std::to_string(station) + "," + std::to_string(points));
}

std::string panTiltReady(std::string_view text) {
  return panTiltLine("R," + std::string(text));
}

std::string panTiltModes(bool scan, bool odometry) {
  return panTiltLine(std::string("M,") + (scan ? "S" : "") + (odometry ? "O" : "") +
                     (!scan && !odometry ? "-" : ""));
}

std::string panTiltHeartbeat() {
  return panTiltLine("H");
}

std::string panTiltStart() {
  return panTiltLine("G");
}

void PanTiltParser::endLine(std::vector<PanTiltMessage>& out) {
  std::string_view l = line_;
  if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  const bool overlong = overlong_;
  overlong_ = false;
  if (l.empty() && !overlong) return;  // an empty line (a lone "\r\n") is no line
  const auto star = l.rfind('*');
  if (overlong || star == std::string_view::npos || star + 3 != l.size()) {
    ++badLines_;
    return;
  }
  const int hi = hexDigit(l[star + 1]), lo = hexDigit(l[star + 2]);
  const auto body = l.substr(0, star);
  if (hi < 0 || lo < 0) {
    ++badLines_;
    return;
  }
  if (checksum(body) != static_cast<std::uint8_t>(hi * 16 + lo)) {
    ++badSums_;
    return;
  }
  auto m = decodePanTiltBody(body);
  if (!m) {
    ++badLines_;
    return;
  }
  ++lines_;
  out.push_back(std::move(*m));
}

std::vector<PanTiltMessage> PanTiltParser::feed(const std::uint8_t* data, std::size_t size) {
  std::vector<PanTiltMessage> out;
  bytes_ += size;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      endLine(out);
      line_.clear();
    } else if (line_.size() < kPanTiltMaxLine + 4) {  // body, '*', two digits, '\r'
      line_.push_back(c);
    } else {
      overlong_ = true;  // the rest of it is dropped up to its end
    }
  }
  return out;
}

}  // namespace traverse::sensors
