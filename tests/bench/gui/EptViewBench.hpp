#pragma once
// bench_gui_view's parts shared by its two modes (ViewBench.cpp: the hall, whole clouds;
// EptViewBench.cpp: a building as an EPT index and whole, side by side).
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "window/CloudView.hpp"

namespace traverse::bench {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point since);

struct Frame {
  double wall = 0, cpu = 0;  // [s] medians: wall clock, and the process's CPU (all threads)
};

// The median of `frames` rendered and read-back frames; `before` runs before each (may be empty).
Frame medianFrame(gui::CloudView& view, int frames, const std::function<void()>& before);

struct EptBenchSettings {
  int frames = 5;           // frames whose median is reported
  double wholeUpTo = 10.0;  // [millions] the whole cloud too, up to this size
  // Where the building and its index are made; empty: a temporary folder, deleted after each
  // size. Given: kept there (DIR/building-<millions>M-ept) and reused by later runs.
  std::string keep;
  double zoom = 1.0;        // the camera F times closer than the overview (vtkCamera::Dolly)
  double clipAbove = -1.0;  // [m] above the lowest point: the points higher are hidden; < 0: none
  std::string screenshot;   // the refined still frame of each size: <screenshot>-<millions>M.png
};

// For each size [millions of points]: generate, index, open, measure; the whole cloud too up
// to `wholeUpTo` millions. The view's budget, point size and EDL are left as the caller set.
void runEptBench(gui::CloudView& view, const std::vector<double>& millions,
                 const EptBenchSettings& settings);

}  // namespace traverse::bench
