// Prints the 3-D view's frame time for clouds of 1, 10 and 30 M points (or the counts given):
// a full still frame, a frame while the camera moves (the level-of-detail subset), the time
// to add the cloud and to pick a point. The cloud is a synthetic 60 x 20 x 3 m hall (floor,
// ceiling, walls and scattered clutter) with intensity, seen from the iso view.
//   xvfb-run -a -s "-screen 0 1600x1000x24" bench_gui_view [--lod N] [--frames K] [MILLIONS...]
// With --ept [--whole-up-to M] it opens a generated building as an EPT index and (up to M
// millions, 10 by default) as the whole cloud, side by side (EptViewBench.cpp): index time,
// first frame, refinement, still and moving frames (the camera turning 1 degree a frame),
// pick, resident memory. --keep DIR makes the building and index in DIR and leaves them there
// for the next run (which reuses them: no 60 s of generating and indexing per 30 M run);
// --screenshot STEM saves each size's refined still frame as STEM-<millions>M.png.
// --budget STILL,MOVING sets the indexed cloud's point budget (the window's default
// otherwise), --point-size PX the point size (automatic otherwise), --edl turns on eye-dome
// lighting, --zoom F moves the camera F times closer to the building's centre than the
// overview, --clip-above H hides the points more than H m above the lowest (View > Hide
// Points Above: the rooms seen from above, not the ceiling).
// --lod sets the level-of-detail subset (the view's default otherwise; the window uses
// 300 k), --frames the frames whose median is reported (5). Frames are wall time and, in
// brackets, the process's CPU time (all threads) over the frame.
#include <QApplication>
#include <QTest>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "BenchClock.hpp"  // cpuSeconds: every thread, llvmpipe's included
#include "EptViewBench.hpp"
#include "core/PointCloud.hpp"
#include "window/CloudView.hpp"
#include "window/Window.hpp"
#include "window/octree/PointBudget.hpp"

using namespace traverse;
using bench::Clock;
using bench::Frame;
using bench::seconds;

namespace {

const char* const kUsage =
    "usage: bench_gui_view [--lod N] [--frames K] [MILLIONS...]   (default 1 10 30)\n"
    "       bench_gui_view --ept [--whole-up-to M] [--frames K] [--budget STILL,MOVING]\n"
    "                      [--point-size PX] [--edl] [--keep DIR] [--screenshot STEM] "
    "[--zoom F] [--clip-above H] [MILLIONS...]\n"
    "  --lod N            level-of-detail subset of a whole cloud while moving (view default)\n"
    "  --frames K         frames whose median is reported (5)\n"
    "  --ept              a generated building as an EPT index beside the whole cloud\n"
    "  --whole-up-to M    the whole cloud too, up to M millions (10)\n"
    "  --budget S,M       the indexed cloud's point budget, still and moving (window default)\n"
    "  --point-size PX    point size in pixels (automatic)\n"
    "  --edl              eye-dome lighting on\n"
    "  --keep DIR         make the building and its index in DIR and keep them for later runs\n"
    "  --zoom F           move the camera F times closer than the overview (1)\n"
    "  --clip-above H     hide the points more than H m above the building's floor\n"
    "  --screenshot STEM  save the refined still frame of each size as STEM-<millions>M.png\n"
    "Run under an X display: xvfb-run -a -s \"-screen 0 1600x1000x24\" bench_gui_view ...\n";

PointCloud hall(std::size_t n) {
  PointCloud cloud;
  cloud.positions.resize(n);
  cloud.intensity.resize(n);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const float a = u(rng), b = u(rng);
    Eigen::Vector3f p;
    switch (i % 6) {
      case 0: p = {60 * a, 20 * b, 0}; break;         // floor
      case 1: p = {60 * a, 20 * b, 3}; break;         // ceiling
      case 2: p = {60 * a, 0, 3 * b}; break;          // long walls
      case 3: p = {60 * a, 20, 3 * b}; break;
      case 4: p = {60 * std::round(a), 20 * b, 3 * u(rng)}; break;  // end walls
      default: p = {60 * a, 20 * b, 1.5f * u(rng)}; break;          // clutter
    }
    cloud.positions[i] = p;
    cloud.intensity[i] = 20.0f + 200.0f * u(rng);
  }
  return cloud;
}

}  // namespace

namespace traverse::bench {

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

Frame medianFrame(gui::CloudView& view, int frames, const std::function<void()>& before) {
  std::vector<double> times, cpu;
  for (int k = 0; k < frames; ++k) {
    if (before) before();
    const auto t0 = Clock::now();
    const double c0 = cpuSeconds();
    view.grabImage();  // renders and reads back: the frame is finished, not just queued
    times.push_back(seconds(t0));
    cpu.push_back(cpuSeconds() - c0);
  }
  std::sort(times.begin(), times.end());
  std::sort(cpu.begin(), cpu.end());
  return {times[times.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace traverse::bench

int main(int argc, char** argv) {
  std::vector<double> millions;
  long lod = -1;
  int frames = 5;
  bool ept = false, edl = false;
  float pointSize = 0.0f;
  bench::EptBenchSettings settings;
  gui::PointBudget budget;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--lod" && i + 1 < argc) {
      lod = std::atol(argv[++i]);
    } else if (arg == "--ept") {
      ept = true;
    } else if (arg == "--whole-up-to" && i + 1 < argc) {
      settings.wholeUpTo = std::atof(argv[++i]);
    } else if (arg == "--frames" && i + 1 < argc) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--keep" && i + 1 < argc) {
      settings.keep = argv[++i];
    } else if (arg == "--screenshot" && i + 1 < argc) {
      settings.screenshot = argv[++i];
    } else if (arg == "--budget" && i + 1 < argc) {
      unsigned long long still = 0, moving = 0;
      if (std::sscanf(argv[++i], "%llu,%llu", &still, &moving) != 2 || still == 0 || moving == 0) {
        std::fprintf(stderr,
                     "bench_gui_view: --budget wants STILL,MOVING points (e.g. 750000,80000)\n");
        return 2;
      }
      budget.still = still;
      budget.moving = moving;
    } else if (arg == "--point-size" && i + 1 < argc) {
      pointSize = static_cast<float>(std::atof(argv[++i]));
    } else if (arg == "--edl") {
      edl = true;
    } else if (arg == "--help" || arg == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (arg == "--zoom" && i + 1 < argc) {
      settings.zoom = std::atof(argv[++i]);
    } else if (arg == "--clip-above" && i + 1 < argc) {
      settings.clipAbove = std::atof(argv[++i]);
    } else if (arg.empty() || arg[0] == '-') {
      std::fprintf(stderr, "bench_gui_view: unknown option %s\n%s", arg.c_str(), kUsage);
      return 2;
    } else {
      millions.push_back(std::atof(argv[i]));
    }
  }
  if (millions.empty()) millions = {1, 10, 30};
  gui::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  gui::CloudView view;
  view.resize(1280, 800);
  if (lod >= 0) view.setLodThreshold(static_cast<std::size_t>(lod));
  view.show();
  if (!QTest::qWaitForWindowExposed(&view)) {
    std::fprintf(stderr, "bench_gui_view: no window (is there an X display?)\n");
    return 1;
  }
  view.setPointBudget(budget);
  view.setPointSize(pointSize);
  if (edl) view.setEyeDomeLighting(true);
  std::printf("view 1280 x 800, level-of-detail subset %zu points\n", view.lodThreshold());
  if (ept) {
    settings.frames = frames;
    bench::runEptBench(view, millions, settings);
    return 0;
  }
  for (double m : millions) {
    const auto n = static_cast<std::size_t>(m * 1e6);
    PointCloud cloud = hall(n);
    view.removeAll();
    auto t0 = Clock::now();
    view.addCloud(cloud);
    const double add = seconds(t0);
    cloud = PointCloud();  // the view holds its own copy
    view.setInteracting(false);
    const Frame still = bench::medianFrame(view, frames, {});
    view.setInteracting(true);
    const Frame moving = bench::medianFrame(view, frames, {});
    const std::size_t drawn = view.drawnPointCount();
    view.setInteracting(false);
    t0 = Clock::now();
    const auto hit = view.pick(QPoint(640, 400));
    const double pick = seconds(t0);
    std::printf("%5.1f M points: add %.2f s, still frame %.0f ms (cpu %.0f), moving frame %.0f ms "
                "(cpu %.0f; %zu points drawn), pick %.0f ms%s\n",
                m, add, still.wall * 1e3, still.cpu * 1e3, moving.wall * 1e3, moving.cpu * 1e3,
                drawn, pick * 1e3, hit ? "" : " (no hit)");
    std::fflush(stdout);
  }
  return 0;
}
