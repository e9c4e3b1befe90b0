#include "io/rosbag2/Rosbag2Info.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "io/rosbag2/Rosbag2Reader.hpp"

namespace traverse {
std::string ros2InfoSize(std::uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 4) {
    v /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %s", v, units[u]);
  return buf;
}

std::string ros2InfoStamp(std::int64_t ns) {
  const std::int64_t sec = ns / 1000000000, frac = ns % 1000000000;
  const auto t = static_cast<std::time_t>(sec);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char date[40];
  std::strftime(date, sizeof date, "%b %d %Y %H:%M:%S", &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s.%09lld UTC (%lld.%09lld)", date,
                static_cast<long long>(frac), static_cast<long long>(sec),
                static_cast<long long>(frac));
  return buf;
}


Result<std::string> describeRosbag2(const std::string& path) {
  auto reader = rosbag2::Rosbag2Reader::open(path);
  if (!reader) return reader.error();
  const auto& s = reader->summary();
  std::ostringstream o;
  o << "Files:             ";
  for (std::size_t i = 0; i < s.files.size(); ++i) {
    if (i > 0) o << "\n                   ";
    o << std::filesystem::path(s.files[i]).filename().string();
  }
  o << "\nBag size:          " << ros2InfoSize(s.bagSize) << "\n";
  o << "Storage id:        " << s.storageId << "\n";
  const std::int64_t dur = s.messageCount ? s.endNs - s.startNs : 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%lld.%09llds", static_cast<long long>(dur / 1000000000),
                static_cast<long long>(dur % 1000000000));
  o << "Duration:          " << buf << "\n";
  if (s.messageCount) {
    o << "Start:             " << ros2InfoStamp(s.startNs) << "\n";
    o << "End:               " << ros2InfoStamp(s.endNs) << "\n";
  }
  o << "Messages:          " << s.messageCount << "\n";
  o << "Topic information: ";
  for (std::size_t i = 0; i < s.topics.size(); ++i) {
    const auto& t = s.topics[i];
    if (i > 0) o << "                   ";
    o << "Topic: " << t.name << " | Type: " << t.type << " | Count: " << t.messageCount
      << " | Serialization Format: " << t.serializationFormat << "\n";
  }
  if (s.topics.empty()) o << "\n";
  return o.str();
}

}  // namespace traverse
