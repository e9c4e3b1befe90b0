#pragma once
// The VLP-16's clock on the host's. A data or position packet carries the time of its first
// firing in microseconds past the top of the hour (the sensor's own clock, or GPS time with
// a PPS lock). A live stream needs absolute times, so this class
//  - unwraps the hour: a step back of more than half an hour is the counter passing the
//    top of the hour (and a step forward of more than half an hour a late packet from
//    before it), so sensor times keep rising across the rollover;
//  - maps sensor time onto the host clock by one offset, host = sensor + offset. Arrival is
//    always after firing, so the smallest (arrival - sensor) seen is the offset plus the
//    least transport delay. During the first `settleSeconds` the offset is that running
//    minimum (not settled()); then it is held constant, so stamps follow the sensor's
//    clock exactly and no host jitter (scheduling, a busy CPU, a late burst) reaches them.
//    The smallest difference of each `windowSeconds` window is still watched: when it is
//    more than `toleranceSeconds` away from the offset (the two clocks drift apart) the
//    offset slews toward it at `slewPpm`, never in a step;
//  - a difference more than `resyncSeconds` away (the sensor rebooted, GPS locked) starts
//    the mapping afresh, and is counted.
// Pure and deterministic; not thread-safe (one per stream).
#include <cstddef>
#include <cstdint>

namespace traverse::sensors {

struct VelodyneClockSettings {
  double settleSeconds = 1.0;      // [s] of stream before the offset is held
  double windowSeconds = 10.0;     // [s] per drift check
  double toleranceSeconds = 5e-4;  // [s] drift left alone
  double slewPpm = 100.0;          // [1e-6 s/s] how fast the offset follows a drift
  double resyncSeconds = 1.0;      // [s] a jump this large restarts the mapping
};

class VelodyneClock {
 public:
  explicit VelodyneClock(VelodyneClockSettings settings = {}) : settings_(settings) {}

  // Feeds one packet: its µs-past-hour stamp and its host arrival [s]; returns its unwrapped
  // sensor time [s] (host time = that + offset()).
  double add(std::uint32_t microsPastHour, double hostArrival);
  // add() and the host time of the packet with the offset as it now stands.
  double stamp(std::uint32_t microsPastHour, double hostArrival) {
    const double t = add(microsPastHour, hostArrival);
    return t + offset_;
  }

  double offset() const { return offset_; }  // host - unwrapped sensor [s]
  bool settled() const { return settled_; }
  std::size_t hourRollovers() const { return rollovers_; }
  std::size_t resyncs() const { return resyncs_; }  // mapping restarts after the first
  std::size_t slews() const { return slews_; }      // drift windows that moved the offset

 private:
  void restart(std::uint32_t us, double hostArrival);

  VelodyneClockSettings settings_;
  bool started_ = false, settled_ = false;
  std::uint32_t previousMicros_ = 0;
  double unwrapped_ = 0.0;  // [s] sensor time
  double offset_ = 0.0;
  double streamStart_ = 0.0, windowStart_ = 0.0, windowMin_ = 0.0, lastArrival_ = 0.0;
  double slewTarget_ = 0.0;
  bool slewing_ = false;
  std::size_t rollovers_ = 0, resyncs_ = 0, slews_ = 0;
};

}  // namespace traverse::sensors
