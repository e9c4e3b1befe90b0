#pragma once
// What the 2-D scanner drivers (Hokuyo over SCIP, RPLidar over serial) hand the recorder:
// a sensor_msgs/LaserScan with the host time its last byte arrived; and the host's wall
// clock they stamp with.
#include <chrono>

#include "io/messages/Messages.hpp"

namespace traverse::devices {

struct TimedLaserScan {
  msg::LaserScan scan;
  double arrival = 0.0;  // [s since 1970] host time the scan was complete
};

// [s since 1970] the host's wall clock (system_clock).
inline double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace traverse::devices
