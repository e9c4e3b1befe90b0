#include "sensors/Scip2.hpp"

#include <cstdlib>

namespace traverse::sensors {
namespace {

bool isScanEcho(const std::string& e) {
  if (e.size() < 12) return false;
  const std::string c = e.substr(0, 2);
  return c == "GD" || c == "GS" || c == "MD" || c == "MS" || c == "ME";
}

bool number(const std::string& text, std::size_t at, std::size_t n, int& value) {
  if (at + n > text.size()) return false;
  value = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    value = value * 10 + (text[i] - '0');
  }
  return true;
}

// A payload or status line with its checksum: true when it matches; `line` loses it. On
// KEY:value lines (`keyValue`) the ';' before the checksum is not summed, and dropped.
bool checkLine(std::string& line, bool keyValue) {
  if (line.size() < 2) return false;
  const char sum = line.back();
  line.pop_back();
  if (keyValue && line.back() == ';') {
    line.pop_back();
    return scipChecksum(line) == sum;
  }
  return scipChecksum(line) == sum;
}

}  // namespace

char scipChecksum(const std::string& text) {
  unsigned sum = 0;
  for (unsigned char c : text) sum += c;
  return static_cast<char>((sum & 0x3F) + 0x30);
}

std::string scipLine(const std::string& text, bool keyValue) {
  if (keyValue) return text + ";" + scipChecksum(text);
  return text + scipChecksum(text);
}

std::string scipEncode(std::uint32_t value, int characters) {
  std::string out(static_cast<std::size_t>(characters), '0');
  for (int i = characters - 1; i >= 0; --i) {
    out[static_cast<std::size_t>(i)] = static_cast<char>((value & 0x3F) + 0x30);
    value >>= 6;
  }
  return out;
}

bool scipDecode(const std::string& text, std::size_t at, int characters, std::uint32_t& value) {
  if (at + static_cast<std::size_t>(characters) > text.size()) return false;
  value = 0;
  for (int i = 0; i < characters; ++i) {
    const int c = static_cast<unsigned char>(text[at + static_cast<std::size_t>(i)]) - 0x30;
    if (c < 0 || c > 0x3F) return false;
    value = (value << 6) | static_cast<std::uint32_t>(c);
  }
  return true;
}

std::vector<ScipReply> ScipParser::feed(const std::uint8_t* data, std::size_t size) {
  std::vector<ScipReply> out;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\r') continue;  // some firmware ends lines with CR LF
    if (c != '\n') {
      line_ += c;
      if (pendingBytes_ + line_.size() > maxReplyBytes_) {  // garbage without line ends
        droppedBytes_ += pendingBytes_ + line_.size();
        pending_.clear();
        pendingBytes_ = 0;
        line_.clear();
      }
      continue;
    }
    if (!line_.empty()) {
      pendingBytes_ += line_.size() + 1;
      pending_.push_back(std::move(line_));
      line_.clear();
      continue;
    }
    if (pending_.empty()) continue;  // a stray empty line
    ScipReply r;
    r.echo = pending_[0];
    if (pending_.size() >= 2) {
      std::string status = pending_[1];
      // A status line is two characters and its checksum (some errors send no checksum).
      if (status.size() == 3) {
        if (!checkLine(status, false)) ++r.badLines;
      } else if (status.size() != 2) {
        ++r.badLines;
      }
      r.status = status.substr(0, 2);
    } else {
      ++r.badLines;
    }
    const bool scan = isScanEcho(r.echo) || r.echo.rfind("TM", 0) == 0;
    for (std::size_t k = 2; k < pending_.size(); ++k) {
      std::string l = pending_[k];
      if (!checkLine(l, !scan)) ++r.badLines;
      r.lines.push_back(std::move(l));
    }
    r.checksumOk = r.badLines == 0;
    if (!r.checksumOk) ++checksumErrors_;
    out.push_back(std::move(r));
    pending_.clear();
    pendingBytes_ = 0;
  }
  return out;
}

Result<std::map<std::string, std::string>> scipKeyValues(const ScipReply& reply) {
  if (!reply.checksumOk) return Error::format(reply.echo + ": a line's checksum does not match");
  std::map<std::string, std::string> out;
  for (const auto& l : reply.lines) {
    const auto colon = l.find(':');
    if (colon == std::string::npos) return Error::format(reply.echo + ": '" + l + "' is no KEY:value");
    out[l.substr(0, colon)] = l.substr(colon + 1);
  }
  return out;
}

Result<ScipScan> decodeScan(const ScipReply& reply) {
  if (!isScanEcho(reply.echo)) return Error::format("'" + reply.echo + "' is no scan command");
  if (!reply.checksumOk) {
    return Error::format(reply.echo + ": a checksum does not match; the scan is dropped");
  }
  ScipScan s;
  const std::string& e = reply.echo;
  s.command = e[0] == 'G' ? 'G' : (e[1] == 'E' ? 'E' : 'M');
  const bool threeChar = e[1] == 'D' || e[1] == 'E';
  if (!number(e, 2, 4, s.startStep) || !number(e, 6, 4, s.endStep) || !number(e, 10, 2, s.cluster) ||
      s.endStep < s.startStep) {
    return Error::format("'" + e + "' has no valid start, end and cluster");
  }
  if (s.command != 'G' && !number(e, 13, 2, s.scansLeft)) {
    return Error::format("'" + e + "' has no scan count");
  }
  const bool data = (s.command == 'G' && reply.status == "00") ||
                    (s.command != 'G' && reply.status == "99");
  if (!data) return Error::format(e + ": status " + reply.status + " carries no scan");
  if (reply.lines.empty()) return Error::format(e + ": no timestamp");
  if (reply.lines[0].size() != 4 || !scipDecode(reply.lines[0], 0, 4, s.timestamp)) {
    return Error::format(e + ": the timestamp is not 4 characters");
  }
  std::string joined;
  for (std::size_t i = 1; i < reply.lines.size(); ++i) joined += reply.lines[i];
  const int cluster = std::max(1, s.cluster);
  const std::size_t steps =
      static_cast<std::size_t>((s.endStep - s.startStep + cluster) / cluster);
  const int width = threeChar ? 3 : 2;
  const std::size_t perStep = s.command == 'E' ? 2 : 1;
  if (joined.size() != steps * perStep * static_cast<std::size_t>(width)) {
    return Error::format(e + ": " + std::to_string(joined.size()) + " data characters for " +
                         std::to_string(steps) + " steps");
  }
  s.ranges.reserve(steps);
  for (std::size_t i = 0; i < steps; ++i) {
    std::uint32_t v = 0;
    const std::size_t at = i * perStep * static_cast<std::size_t>(width);
    if (!scipDecode(joined, at, width, v)) return Error::format(e + ": a character out of range");
    s.ranges.push_back(v);
    if (perStep == 2) {
      if (!scipDecode(joined, at + static_cast<std::size_t>(width), width, v)) {
        return Error::format(e + ": a character out of range");
      }
      s.intensities.push_back(v);
    }
  }
  return s;
}

Result<std::uint32_t> decodeTime(const ScipReply& reply) {
  if (reply.echo != "TM1") return Error::format("'" + reply.echo + "' is no TM1 reply");
  if (!reply.checksumOk) return Error::format("TM1: a checksum does not match");
  if (reply.status != "00" || reply.lines.size() != 1 || reply.lines[0].size() != 4) {
    return Error::format("TM1: status " + reply.status + " without a 4-character time");
  }
  std::uint32_t t = 0;
  if (!scipDecode(reply.lines[0], 0, 4, t)) return Error::format("TM1: a character out of range");
  return t;
}

}  // namespace traverse::sensors
