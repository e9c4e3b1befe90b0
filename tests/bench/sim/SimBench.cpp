// Prints the simulator's speed: VLP-16 sweeps and rays per second on N threads, and the
// wall time of a whole recorded session (bag, truth, reference cloud).
// For a hokuyo-3 scene (seminar-epochs) also the UTM-30LX scans per second, for a
// static-pantilt scene (flat-4-rooms) the station scans per second.
//   bench_sim [SCENE] [SECONDS] [OUT_DIR]     (defaults: corridor-55m 60 /tmp/traverse-bench-sim)
#include <chrono>
#include <cstdio>
#include <string>

#include "sim/Simulator.hpp"

using namespace traverse;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const std::string scene = argc > 1 ? argv[1] : "corridor-55m";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 60.0;
  const std::string out = argc > 3 ? argv[3] : "/tmp/traverse-bench-sim";
  sim::SimulationSettings settings;
  settings.duration = seconds;
  auto loaded = sim::loadScene(scene);
  if (!loaded) {
    std::fprintf(stderr, "bench_sim: %s\n", loaded.error().message.c_str());
    return 1;
  }
  auto session = sim::Session::create(*loaded, settings);
  if (!session) {
    std::fprintf(stderr, "bench_sim: %s\n", session.error().message.c_str());
    return 1;
  }
  const auto& lrfs = (*session)->lrfs();
  if (!lrfs.empty()) {  // LaserScans alone, one thread
    const std::size_t scans = std::min<std::size_t>(400, lrfs[0]->scanCount());
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < scans; ++k) {
      for (const auto& lrf : lrfs) lrf->scan(k);
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf(
        "%s: %zu x 3 UTM-30LX scans on 1 thread in %.3f s: %.0f scans/s, %.2f M rays/s "
        "(real time needs 120 scans/s)\n",
        scene.c_str(), scans, dt, 3 * scans / dt, 3 * scans * 1081 / dt / 1e6);
  }
  if (const auto* pantilt = (*session)->panTilt()) {
    const auto& stations = (*session)->stopAndGo().stations;
    std::size_t rays = 0;
    const auto t0 = Clock::now();
    for (const auto& st : stations) rays += pantilt->scan(st).rays;
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("%s: %zu pan-tilt stations (%zu rays) on 1 thread in %.3f s: %.2f M rays/s\n",
                scene.c_str(), stations.size(), rays, dt, rays / dt / 1e6);
  }
  // Sweeps alone, one thread.
  const std::size_t n =
      (*session)->hasVlp16() ? std::min<std::size_t>(50, (*session)->sweepCount()) : 0;
  std::size_t rays = 0;
  auto t0 = Clock::now();
  for (std::size_t k = 0; k < n; ++k) rays += (*session)->sweep(k).rays;
  const double single = std::chrono::duration<double>(Clock::now() - t0).count();
  if (n > 0) {
    std::printf("%s: %zu sweeps on 1 thread in %.3f s: %.1f sweeps/s, %.2f M rays/s\n",
                scene.c_str(), n, single, n / single, rays / single / 1e6);
  }

  t0 = Clock::now();
  auto report = (*session)->record(out);
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!report) {
    std::fprintf(stderr, "bench_sim: %s\n", report.error().message.c_str());
    return 1;
  }
  if (report->sweeps > 0) {
    std::printf(
        "%s: %.0f s session, %zu sweeps, %zu points on %d threads: sweeps %.2f s "
        "(%.1f sweeps/s, %.2f M rays/s)\n",
        scene.c_str(), report->duration, report->sweeps, report->points, settings.threads,
        report->sweepSeconds, report->sweeps / report->sweepSeconds,
        report->rays / report->sweepSeconds / 1e6);
  } else {
    std::printf("%s: %.0f s session with %s: %zu LaserScans, %zu stations, %zu points\n",
                scene.c_str(), report->duration, report->rig.c_str(), report->scans,
                report->stations, report->points);
  }
  std::printf("%s: whole session with bag, truth and %zu-point reference: %.2f s wall\n",
              scene.c_str(), report->referencePoints, total);
  return 0;
}
