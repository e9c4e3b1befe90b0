#include "sensors/PcapInfo.hpp"

#include <cstdio>
#include <ctime>
#include <sstream>

#include "sensors/PcapReader.hpp"
#include "sensors/VelodynePcap.hpp"

namespace traverse {
namespace {

std::string utcText(double t) {
  const auto secs = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d %02d:%02d:%09.6f UTC", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min,
                tm.tm_sec + (t - static_cast<double>(secs)));
  return buf;
}

std::string hex2(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", v & 0xFF);
  return buf;
}

}  // namespace

Result<std::string> describePcap(const std::string& path) {
  using namespace sensors;
  auto reader = PcapReader::open(path);
  if (!reader) return reader.error();
  std::ostringstream o;
  o << "File:             " << path << "\n";
  o << "Format:           pcap 2.4 (" << (reader->nanosecond() ? "ns" : "µs") << " timestamps, "
    << (reader->byteSwapped() ? "big" : "little") << " endian, link type "
    << reader->linkType() << ", snaplen " << reader->snapLength() << ")\n";
  VelodynePcapOptions options;
  auto cap = decodeVelodynePcap(path, options);
  if (!cap) return cap.error();
  o << "Data packets:     " << cap->dataPackets << " (port 2368)";
  if (cap->badPackets) o << ", " << cap->badPackets << " rejected";
  o << "\nPosition packets: " << cap->positionPackets << " (port 8308)\n";
  o << "Other datagrams:  " << cap->otherDatagrams << "\n";
  if (cap->dataPackets > 0) {
    o << "Product:          " << velodyneModelName(cap->model) << " (product id "
      << hex2(cap->productId) << ")\n";
    o << "Return mode:      " << returnModeName(cap->returnMode) << "\n";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f s", cap->lastTime - cap->firstTime);
    o << "Start:            " << utcText(cap->firstTime) << "\n";
    o << "Duration:         " << buf << "\n";
    std::snprintf(buf, sizeof buf, "%.2f", cap->revolutions);
    o << "Revolutions:      " << buf << " (" << cap->sweeps.size() << " sweeps, first and last "
      << "may be partial)\n";
    std::size_t points = 0;
    for (const auto& s : cap->sweeps) points += s.cloud.size();
    o << "Points:           " << points << "\n";
  }
  for (const auto& p : cap->positions) {
    if (p.nmea.empty()) continue;
    o << "NMEA:             " << p.nmea << "\n";
    if (p.rmc) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.7f°, %.7f° (%s, PPS %s)", p.rmc->latitudeDeg,
                    p.rmc->longitudeDeg, p.rmc->valid ? "valid fix" : "no fix",
                    ppsStatusName(p.pps));
      o << "GPS position:     " << buf << "\n";
    }
    break;
  }
  for (const auto& w : cap->warnings) o << "Warning:          " << w << "\n";
  return o.str();
}

}  // namespace traverse
