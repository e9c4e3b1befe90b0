// bench_images: how often chooseImages() picks the known least-blurred frame.
//
//   bench_images [--dir DIR] [--whole-frame] [--gyro W] [--exponent E] [--session NAME]
//
// Four simulated backpack-vlp16 sessions (corridor-55m seeds 2 and 3 and corridor-room seed 4
// for 40 s, hall-glass seed 7 for 60 s), simulated once into DIR (default:
// $TMPDIR/traverse-bench-images; delete it after a simulator change). Keyframes as the SLAM makes them (a node after
// 1 m or 15 deg) on the true poses; a (keyframe, camera) pair is a hit when the chosen frame's
// blur (images.json blurLength; below 0.5 px the simulator applies none) is the least of the
// candidates'. Prints per session and in all: hits, pairs, within 10 % of the least blur.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/Trajectory.hpp"
#include "images/ImageSelection.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/Simulator.hpp"

namespace fs = std::filesystem;
using namespace traverse;

namespace {

struct Session {
  std::string scene;
  double seconds;
  std::uint64_t seed;
};

std::optional<std::string> ensureSession(const std::string& base, const Session& s) {
  const std::string dir = base + "/" + s.scene + "." +
                          std::to_string(s.seed) + ".v2";
  if (fs::exists(dir + "/complete")) return dir;
  std::fprintf(stderr, "simulating %s seed %llu (%.0f s) into %s\n", s.scene.c_str(),
               static_cast<unsigned long long>(s.seed), s.seconds, dir.c_str());
  sim::SimulationSettings settings;
  settings.rig = "backpack-vlp16";
  settings.duration = s.seconds;
  settings.seed = s.seed;
  settings.writeReference = false;
  const std::string building = dir + ".building.bench";
  fs::remove_all(building);
  auto r = sim::simulate(s.scene, building, settings);
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().message.c_str());
    return std::nullopt;
  }
  std::ofstream(building + "/complete") << "ok\n";
  std::error_code ec;
  fs::rename(building, dir, ec);
  if (ec) fs::remove_all(building);
  return dir;
}

std::vector<images::KeyframeSpan> truthKeyframes(const BagReader& bag, const Trajectory& truth) {
  std::vector<double> stamps;
  BagQuery q;
  q.topics = {"/velodyne_points"};
  (void)bag.read(q, [&](const BagMessageView& m) -> Status {
    auto h = ros::decodeHeader(m.data, m.size);
    if (h) stamps.push_back(h->stamp.toSec());
    return Status::success();
  });
  std::vector<images::KeyframeSpan> spans;
  std::optional<StampedPose> last;
  for (double t : stamps) {
    auto p = truth.at(t);
    if (!p) continue;
    if (last && (p->translation - last->translation).norm() < 1.0 &&
        p->rotation.angularDistance(last->rotation) < 15.0 * M_PI / 180.0) {
      spans.back().to = t + 0.1;
      continue;
    }
    last = *p;
    spans.push_back({static_cast<std::uint32_t>(spans.size()), t, t + 0.1});
  }
  return spans;
}

double effectiveBlur(double b) { return b < 0.5 ? 0.0 : b; }

// Whole blur as a standard deviation [px]: the optics' 0.5 px Gaussian and the motion box
// (variance L^2 / 12); frames within 1 % of each other are indistinguishable (ties).
double wholeBlur(double motion) { return std::sqrt(0.25 + motion * motion / 12.0); }

struct Count {
  int pairs = 0, hits = 0, ties = 0, close = 0;
};

Count evaluate(const std::string& dir, const images::SelectionSettings& settings) {
  Count n;
  auto bag = BagReader::open(dir + "/recording.bag");
  auto truth = readTum(dir + "/trajectory_gt.tum");
  if (!bag || !truth) {
    std::fprintf(stderr, "%s: cannot be read\n", dir.c_str());
    return n;
  }
  std::map<std::pair<std::string, long long>, double> blur;
  std::ifstream in(dir + "/images.json");
  const nlohmann::json truthImages = nlohmann::json::parse(in);
  for (const auto& f : truthImages["frames"]) {
    blur[{f["topic"].get<std::string>(), std::llround(f["stamp"].get<double>() * 1e4)}] =
        f["blurLength"].get<double>();
  }
  auto chosen = images::chooseImages(*bag, truthKeyframes(*bag, *truth), "", settings);
  if (!chosen) {
    std::fprintf(stderr, "%s\n", chosen.error().message.c_str());
    return n;
  }
  auto blurOf = [&](const std::string& topic, double stamp) {
    auto it = blur.find({topic, std::llround(stamp * 1e4)});
    if (it == blur.end()) std::fprintf(stderr, "no truth for %s %.6f\n", topic.c_str(), stamp);
    return it == blur.end() ? NAN : effectiveBlur(it->second);
  };
  for (const auto& span : *chosen) {
    for (const auto& c : span) {
      double least = INFINITY;
      for (const auto& cand : c.candidates) least = std::min(least, blurOf(c.topic, cand.stamp));
      const double picked = blurOf(c.topic, c.stamp);
      ++n.pairs;
      n.hits += picked - least < 1e-9;
      n.ties += wholeBlur(picked) <= 1.01 * wholeBlur(least);
      n.close += picked - least <= 0.1 * least + 1e-9;
    }
  }
  return n;
}

void print(const std::string& name, const Count& n, double seconds) {
  std::printf("%-22s %4d / %4d = %5.1f %%  (with ties: %5.1f %%; within 10 %% of the least "
              "blur: %5.1f %%)  %.1f s\n",
              name.c_str(), n.hits, n.pairs, 100.0 * n.hits / std::max(1, n.pairs),
              100.0 * n.ties / std::max(1, n.pairs), 100.0 * n.close / std::max(1, n.pairs),
              seconds);
}

}  // namespace

int main(int argc, char** argv) {
  std::string base = (fs::temp_directory_path() / "traverse-bench-images").string();
  std::string only;
  images::SelectionSettings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--dir" && more) {
      base = argv[++i];
    } else if (a == "--whole-frame") {
      settings.sharedView = false;
    } else if (a == "--gyro" && more) {
      settings.gyroWeight = std::atof(argv[++i]);
    } else if (a == "--exponent" && more) {
      settings.shared.magnificationExponent = std::atof(argv[++i]);
    } else if (a == "--denoise" && more) {
      settings.focus.denoiseSigma = std::atof(argv[++i]);
    } else if (a == "--session" && more) {
      only = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: bench_images [--dir DIR] [--whole-frame] [--gyro W] "
                   "[--exponent E] [--denoise SIGMA] [--session corridor-55m.2]\n");
      return 2;
    }
  }
  fs::create_directories(base);
  const std::vector<Session> sessions = {{"corridor-55m", 40.0, 2},
                                         {"corridor-55m", 40.0, 3},
                                         {"hall-glass", 60.0, 7},
                                         {"corridor-room", 40.0, 4}};
  std::printf("shared view %s, gyro weight %.3g per rad/s, magnification exponent %.3g, "
              "denoise %.3g px\n",
              settings.sharedView ? "on" : "off", settings.gyroWeight,
              settings.shared.magnificationExponent, settings.focus.denoiseSigma);
  Count all;
  for (const auto& s : sessions) {
    const std::string name = s.scene + "." + std::to_string(s.seed);
    if (!only.empty() && only != name) continue;
    auto dir = ensureSession(base, s);
    if (!dir) return 1;
    const auto t0 = std::chrono::steady_clock::now();
    const Count n = evaluate(*dir, settings);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print(name, n, secs);
    all.pairs += n.pairs;
    all.hits += n.hits;
    all.ties += n.ties;
    all.close += n.close;
  }
  print("all sessions", all, 0.0);
  return 0;
}
