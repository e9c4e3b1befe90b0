#pragma once
// bench_gui_view's parts shared by its two modes (ViewBench.cpp: the hall, whole clouds;
// EptViewBench.cpp: a building as an EPT index and whole, side by side).
#include <chrono>
#include <functional>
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

// For each size [millions of points]: generate, index, open, measure; the whole cloud too up
// to `wholeUpTo` millions. Files go to a temporary folder, deleted after each size.
void runEptBench(gui::CloudView& view, const std::vector<double>& millions, int frames,
                 double wholeUpTo);

}  // namespace traverse::bench
