#include "io/recording/RecordingInfoFormat.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "io/mcap/McapReader.hpp"
#include "io/recording/Recording.hpp"
#include "io/rosbag2/Rosbag2Info.hpp"

namespace traverse {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> mcapFilesOf(const std::string& path) {
  std::error_code ec;
  fs::path p(path);
  if (fs::is_regular_file(p, ec) && p.filename() == "metadata.yaml") p = p.parent_path();
  if (!fs::is_directory(p, ec)) return {path};
  std::vector<std::string> files;
  std::ifstream meta(p / "metadata.yaml");
  std::string line;
  bool inPaths = false;
  while (std::getline(meta, line)) {
    const auto b = line.find_first_not_of(" \t");
    const std::string t = b == std::string::npos ? std::string() : line.substr(b);
    if (inPaths && t.rfind("- ", 0) == 0) {
      std::string f = t.substr(2);
      while (!f.empty() && (f.back() == '\r' || f.back() == ' ' || f.back() == '"')) f.pop_back();
      if (!f.empty() && f.front() == '"') f.erase(0, 1);
      files.push_back((p / f).string());
      continue;
    }
    inPaths = t == "relative_file_paths:";
  }
  if (files.empty()) {
    for (const auto& e : fs::directory_iterator(p, ec)) {
      if (e.path().extension() == ".mcap") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  }
  return files;
}

}  // namespace

bool isMcapBagFolder(const std::string& path) {
  std::error_code ec;
  fs::path p(path);
  if (fs::is_regular_file(p, ec) && p.filename() == "metadata.yaml") p = p.parent_path();
  if (!fs::is_directory(p, ec)) return false;
  std::ifstream meta(p / "metadata.yaml");
  if (meta) {
    std::string line;
    while (std::getline(meta, line)) {
      if (line.find("storage_identifier:") != std::string::npos) {
        return line.find("mcap") != std::string::npos;
      }
    }
  }
  for (const auto& e : fs::directory_iterator(p, ec)) {
    if (e.path().extension() == ".mcap") return true;
  }
  return false;
}

Result<std::string> describeMcap(const std::string& path, const Progress& progress) {
  const auto files = mcapFilesOf(path);
  if (files.empty()) return Error::format(path + ": the bag folder holds no .mcap file");
  struct Topic {
    std::string type, encoding;
    std::uint64_t count = 0;
  };
  std::map<std::string, Topic> topics;
  std::uint64_t size = 0, messages = 0, start = 0, end = 0;
  std::size_t chunks = 0;
  std::set<std::string> compressions, libraries, profiles;
  std::vector<std::string> warnings;
  bool any = false, allIndexed = true;
  for (const auto& f : files) {
    auto r = mcap::McapReader::open(f, progress);
    if (!r) return r.error();
    const auto& s = r->summary();
    size += s.sizeBytes;
    messages += s.messageCount;
    chunks += s.chunkCount;
    allIndexed = allIndexed && s.indexed;
    for (const auto& c : s.compressions) compressions.insert(c.empty() ? "none" : c);
    if (!s.library.empty()) libraries.insert(s.library);
    if (!s.profile.empty()) profiles.insert(s.profile);
    for (const auto& w : s.warnings) warnings.push_back(w);
    if (s.messageCount > 0) {
      start = any ? std::min(start, s.startNs) : s.startNs;
      end = any ? std::max(end, s.endNs) : s.endNs;
      any = true;
    }
    for (const auto& c : s.channels) {
      auto& t = topics[c.topic];
      const auto* schema = s.schema(c.schemaId);
      if (schema) t.type = schema->name;
      t.encoding = c.messageEncoding;
      t.count += c.messageCount;
    }
  }
  auto joined = [](const std::set<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
    return out.empty() ? std::string("-") : out;
  };
  std::ostringstream o;
  o << "Files:             ";
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i > 0) o << "\n                   ";
    o << fs::path(files[i]).filename().string();
  }
  o << "\nBag size:          " << ros2InfoSize(size) << "\n";
  o << "Storage id:        mcap\n";
  const std::uint64_t dur = any ? end - start : 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu.%09llus", static_cast<unsigned long long>(dur / 1000000000),
                static_cast<unsigned long long>(dur % 1000000000));
  o << "Duration:          " << buf << "\n";
  if (any) {
    o << "Start:             " << ros2InfoStamp(static_cast<std::int64_t>(start)) << "\n";
    o << "End:               " << ros2InfoStamp(static_cast<std::int64_t>(end)) << "\n";
  }
  o << "Messages:          " << messages << "\n";
  o << "Topic information: ";
  std::size_t i = 0;
  for (const auto& [name, t] : topics) {
    if (i++ > 0) o << "                   ";
    o << "Topic: " << name << " | Type: " << t.type << " | Count: " << t.count
      << " | Serialization Format: " << t.encoding << "\n";
  }
  if (topics.empty()) o << "\n";
  o << "Profile:           " << joined(profiles) << "\n";
  o << "Library:           " << joined(libraries) << "\n";
  o << "Chunks:            " << chunks << " (" << joined(compressions) << ")\n";
  o << "Index:             "
    << (allIndexed ? "summary and message indexes" : "none usable: the file was scanned") << "\n";
  for (const auto& w : warnings) o << "Warning:           " << w << "\n";
  return o.str();
}

}  // namespace traverse
