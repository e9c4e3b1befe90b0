#include "core/Progress.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

namespace traverse {

struct Progress::Shared {
  ReportFn report;
  WarnFn warn;
  std::atomic<bool> cancelled{false};
  std::mutex mutex;  // serialises callbacks so a sink need not be thread-safe
};

Progress::Progress() : shared_(std::make_shared<Shared>()) {}

Progress::Progress(ReportFn report, WarnFn warn) : shared_(std::make_shared<Shared>()) {
  shared_->report = std::move(report);
  shared_->warn = std::move(warn);
}

Progress Progress::child(double from, double to) const {
  Progress c = *this;
  const double span = to_ - from_;
  c.from_ = from_ + span * std::clamp(from, 0.0, 1.0);
  c.to_ = from_ + span * std::clamp(to, 0.0, 1.0);
  return c;
}

void Progress::report(double fraction, const std::string& stage) const {
  if (!shared_->report) return;
  const double f = from_ + (to_ - from_) * std::clamp(fraction, 0.0, 1.0);
  std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->report(f, stage);
}

void Progress::warn(const std::string& message) const {
  if (!shared_->warn) return;
  std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->warn(message);
}

void Progress::cancel() const { shared_->cancelled = true; }
bool Progress::cancelled() const { return shared_->cancelled.load(std::memory_order_relaxed); }

const Progress& Progress::none() {
  static const Progress instance;
  return instance;
}

}  // namespace traverse
