#include "SimSessions.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestData.hpp"
#include "core/Fnv1a.hpp"
#include "sim/SettingsJson.hpp"

namespace traverse::test {
namespace {

namespace fs = std::filesystem;

// The cache key: FNV-1a (core/Fnv1a.hpp) of what makes a session, as 16 hex digits.
struct Fnv : Fnv1a {
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value()));
    return buf;
  }
};

void addFile(Fnv& f, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    f.add("missing:" + path);
    return;
  }
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
    f.add(buf, static_cast<std::size_t>(in.gcount()));
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string p; std::getline(in, p, '|');) {
    if (!p.empty()) out.push_back(p);
  }
  return out;
}

// Sessions of an earlier simulator build are never read again (the key hashes the build):
// each is 0.1-0.4 GB, and a day of rebuilds left 58 of them. Their `complete` file names the
// build that made them; those of another build go, with the SLAM results the change tests
// cached from them (<work>/changes-slam/<session>), and so do the half-built folders of
// processes that are gone.
void pruneOtherBuilds(const fs::path& base, const std::string& buildId) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(base, ec)) {
    const std::string name = entry.path().filename().string();
    const auto building = name.find(".building.");
    bool stale = false;
    if (building != std::string::npos) {
      const long pid = std::strtol(name.c_str() + building + 10, nullptr, 10);
      stale = pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    } else if (std::ifstream complete(entry.path() / "complete"); complete) {
      std::string ok, id;
      complete >> ok >> id;
      stale = id != buildId;
      if (stale) fs::remove_all(fs::path(workDir()) / "changes-slam" / name, ec);
    }
    if (stale) fs::remove_all(entry.path(), ec);
  }
}

}  // namespace

const std::string& simulatorBuildId() {
  static const std::string id = [] {
    Fnv f;
    for (const auto& lib : split(TRAVERSE_SIM_LIBRARIES)) addFile(f, lib);
    return f.hex();
  }();
  return id;
}

std::string simulatedSession(const std::string& scene, const sim::SimulationSettings& settings) {
  Fnv f;
  f.add(simulatorBuildId());
  f.add(scene);
  if (fs::is_regular_file(scene)) addFile(f, scene);  // a scene file, not a built-in name
  f.add(sim::settingsJson(settings));
  // The CPU-independence check (tests/engine/images, ctest label "isa") forces Embree's
  // kernels; such sessions must be simulated anew, not taken from the default run's cache.
  if (const char* isa = std::getenv("TRAVERSE_EMBREE_ISA"); isa && *isa) f.add(isa);
  std::string name = fs::path(scene).stem().string();
  const fs::path base = fs::path(workDir()) / "sessions";
  const std::string data = (base / (name + "-" + f.hex())).string();
  if (fs::exists(data + "/complete")) return data;
  fs::create_directories(base);
  pruneOtherBuilds(base, simulatorBuildId());
  const std::string building = data + ".building." + std::to_string(::getpid());
  fs::remove_all(building);
  auto r = sim::simulate(scene, building, settings);
  if (!r) {
    ADD_FAILURE() << scene << ": " << r.error().message;
    return building;
  }
  std::ofstream(building + "/settings.json") << sim::settingsJson(settings) << "\n";
  std::ofstream(building + "/complete") << "ok " << simulatorBuildId() << "\n";
  std::error_code ec;
  fs::rename(building, data, ec);  // another process may have won the race: its copy is equal
  if (ec) fs::remove_all(building, ec);
  return data;
}

}  // namespace traverse::test
