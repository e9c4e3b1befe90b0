// formatBagInfo mirrors rosbag's Bag.__str__ row by row: a first column padded to the
// longest label, sizes in KB/MB with one decimal, frequencies from median periods.
#include "io/bag/BagInfoFormat.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <utility>
#include <vector>

namespace traverse {
namespace {

using Rows = std::vector<std::pair<std::string, std::string>>;

template <class... A>
std::string fmt(const char* f, A... a) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

std::string humanSize(double size) {
  for (const char* suffix : {"KB", "MB", "GB", "TB", "PB", "EB", "ZB", "YB"}) {
    size /= 1024.0;
    if (size < 1024.0) return fmt("%.1f %s", size, suffix);
  }
  return "-";
}

std::string humanFrequency(double freq) {
  for (const char* suffix : {"Hz", "kHz", "MHz", "GHz", "THz", "PHz", "EHz", "ZHz", "YHz"}) {
    if (freq < 1000.0) return fmt("%.1f %s", freq, suffix);
    freq /= 1000.0;
  }
  return "-";
}

std::string timeToStr(double secs) {
  const std::string frac = fmt("%.2f", secs - std::trunc(secs)).substr(1);
  const std::time_t t = static_cast<std::time_t>(std::floor(secs));
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%b %d %Y %H:%M:%S", &tm);
  return buf + frac;
}

std::string durationStr(double duration) {
  const double secs = std::fmod(duration, 60.0);
  int mins = static_cast<int>(duration / 60);
  const int hrs = mins / 60;
  if (hrs > 0) {
    mins %= 60;
    return fmt("%dhr %d:%02ds (%ds)", hrs, mins, static_cast<int>(secs), static_cast<int>(duration));
  }
  if (mins > 0) return fmt("%d:%02ds (%ds)", mins, static_cast<int>(secs), static_cast<int>(duration));
  return fmt("%.1fs", duration);
}

void compressionRows(const BagInfo& info, double duration, Rows& rows) {
  if (info.chunks == 0) {
    rows.emplace_back("compression", "none");
    return;
  }
  std::vector<const BagCompressionStats*> order;
  for (const auto& s : info.compression) order.push_back(&s);
  // rosbag: reversed(sorted((count, name))) -> most chunks first, ties by name descending.
  std::sort(order.begin(), order.end(), [](const auto* a, const auto* b) {
    return std::tie(a->chunks, a->compression) > std::tie(b->chunks, b->compression);
  });
  std::string text;
  std::uint64_t totalU = 0, totalC = 0;
  bool anyCompressed = false;
  for (const auto* s : order) {
    if (!text.empty()) text += ", ";
    if (s->compression != "none") {
      anyCompressed = true;
      text += fmt("%s [%zu/%zu chunks; %.2f%%]", s->compression.c_str(), s->chunks, info.chunks,
                  100.0 * static_cast<double>(s->compressedBytes) / static_cast<double>(s->uncompressedBytes));
    } else {
      text += fmt("%s [%zu/%zu chunks]", s->compression.c_str(), s->chunks, info.chunks);
    }
    totalU += s->uncompressedBytes;
    totalC += s->compressedBytes;
  }
  rows.emplace_back("compression", text);
  if (!anyCompressed) return;
  const std::string u = humanSize(static_cast<double>(totalU));
  const std::string c = humanSize(static_cast<double>(totalC));
  const int w = static_cast<int>(std::max(u.size(), c.size()));
  if (duration > 0) {
    const std::string ur = humanSize(static_cast<double>(totalU) / duration);
    const std::string cr = humanSize(static_cast<double>(totalC) / duration);
    const int rw = static_cast<int>(std::max(ur.size(), cr.size()));
    rows.emplace_back("uncompressed", fmt("%*s @ %*s/s", w, u.c_str(), rw, ur.c_str()));
    rows.emplace_back("compressed", fmt("%*s @ %*s/s (%.2f%%)", w, c.c_str(), rw, cr.c_str(),
                                        100.0 * static_cast<double>(totalC) / static_cast<double>(totalU)));
  } else {
    rows.emplace_back("uncompressed", fmt("%*s", w, u.c_str()));
    rows.emplace_back("compressed", fmt("%*s", w, c.c_str()));
  }
}

void typeAndTopicRows(const BagInfo& info, Rows& rows) {
  std::size_t typeLen = 0, topicLen = 0, countLen = 0, freqLen = 0;
  for (const auto& t : info.types) typeLen = std::max(typeLen, t.type.size());
  for (const auto& t : info.topics) {
    topicLen = std::max(topicLen, t.topic.size());
    countLen = std::max(countLen, std::to_string(t.messages).size());
    if (t.frequency > 0) freqLen = std::max(freqLen, humanFrequency(t.frequency).size());
  }
  const int tl = static_cast<int>(typeLen);
  for (std::size_t i = 0; i < info.types.size(); ++i) {
    rows.emplace_back(i == 0 ? "types" : "", fmt("%-*s [%s]", tl, info.types[i].type.c_str(),
                                                info.types[i].md5sum.c_str()));
  }
  for (std::size_t i = 0; i < info.topics.size(); ++i) {
    const BagTopicInfo& t = info.topics[i];
    std::string s = fmt("%-*s   %*llu %s", static_cast<int>(topicLen), t.topic.c_str(),
                        static_cast<int>(countLen), static_cast<unsigned long long>(t.messages),
                        t.messages > 1 ? "msgs" : "msg ");
    if (t.frequency > 0) {
      s += fmt(" @ %*s", static_cast<int>(freqLen), humanFrequency(t.frequency).c_str());
    } else {
      s += fmt("   %*s", static_cast<int>(freqLen), "");
    }
    s += fmt(" : %-*s", tl, t.type.c_str());
    if (t.connections > 1) s += fmt(" (%zu connections)", t.connections);
    rows.emplace_back(i == 0 ? "topics" : "", s);
  }
}

}  // namespace

std::string formatBagInfo(const BagInfo& info) {
  Rows rows;
  rows.emplace_back("path", info.path);
  rows.emplace_back("version", info.version);
  if (info.messages == 0 && info.chunks == 0) {
    rows.emplace_back("size", humanSize(static_cast<double>(info.sizeBytes)));
  } else {
    const double start = info.start.toSec(), end = info.end.toSec();
    const double duration = end - start;
    rows.emplace_back("duration", durationStr(duration));
    rows.emplace_back("start", fmt("%s (%.2f)", timeToStr(start).c_str(), start));
    rows.emplace_back("end", fmt("%s (%.2f)", timeToStr(end).c_str(), end));
    rows.emplace_back("size", humanSize(static_cast<double>(info.sizeBytes)));
    rows.emplace_back("messages", std::to_string(info.messages));
    compressionRows(info, duration, rows);
    typeAndTopicRows(info, rows);
  }
  std::size_t first = 0;
  for (const auto& r : rows) first = std::max(first, r.first.size());
  ++first;
  std::string out;
  for (const auto& [field, value] : rows) {
    const std::string label = field.empty() ? "" : field + ":";
    out += label + std::string(first - label.size(), ' ') + " " + value + "\n";
  }
  while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
  return out;
}

Result<std::string> describeBag(const std::string& path, const Progress& progress) {
  auto reader = BagReader::open(path, progress);
  if (!reader.ok()) return reader.error();
  std::string s = formatBagInfo(reader->info());
  for (const auto& w : reader->info().warnings) s += "\nwarning:     " + w;
  return s;
}

}  // namespace traverse
