#include "sensors/VelodyneClock.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::sensors {
namespace {
constexpr std::int64_t kHourUs = 3600LL * 1000000LL;
}

void VelodyneClock::restart(std::uint32_t us, double hostArrival) {
  previousMicros_ = us;
  unwrapped_ = us * 1e-6;
  offset_ = windowMin_ = hostArrival - unwrapped_;
  streamStart_ = windowStart_ = lastArrival_ = hostArrival;
  settled_ = slewing_ = false;
}

double VelodyneClock::add(std::uint32_t microsPastHour, double hostArrival) {
  const std::uint32_t us = microsPastHour % static_cast<std::uint32_t>(kHourUs);
  if (!started_) {
    started_ = true;
    restart(us, hostArrival);
    return unwrapped_;
  }
  std::int64_t delta = static_cast<std::int64_t>(us) - static_cast<std::int64_t>(previousMicros_);
  if (delta < -kHourUs / 2) {
    delta += kHourUs;
    ++rollovers_;
  } else if (delta > kHourUs / 2) {
    delta -= kHourUs;  // a late packet from before the rollover
  }
  previousMicros_ = us;
  unwrapped_ += static_cast<double>(delta) * 1e-6;
  const double candidate = hostArrival - unwrapped_;
  if (std::abs(candidate - offset_) > settings_.resyncSeconds) {
    ++resyncs_;
    restart(us, hostArrival);
    return unwrapped_;
  }
  const double elapsed = std::max(0.0, hostArrival - lastArrival_);
  lastArrival_ = hostArrival;
  if (!settled_) {
    offset_ = std::min(offset_, candidate);
    if (hostArrival - streamStart_ >= settings_.settleSeconds) {
      settled_ = true;
      windowStart_ = hostArrival;
      windowMin_ = candidate;
    }
    return unwrapped_;
  }
  windowMin_ = std::min(windowMin_, candidate);
  if (hostArrival - windowStart_ >= settings_.windowSeconds) {
    if (std::abs(windowMin_ - offset_) > settings_.toleranceSeconds) {
      slewing_ = true;
      slewTarget_ = windowMin_;
      ++slews_;
    }
    windowStart_ = hostArrival;
    windowMin_ = candidate;
  }
  if (slewing_) {
    const double step = elapsed * settings_.slewPpm * 1e-6;
    if (std::abs(slewTarget_ - offset_) <= step) {
      offset_ = slewTarget_;
      slewing_ = false;
    } else {
      offset_ += slewTarget_ > offset_ ? step : -step;
    }
  }
  return unwrapped_;
}

}  // namespace traverse::sensors
