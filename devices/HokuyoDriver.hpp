#pragma once
// The Hokuyo UTM-30LX driver (SCIP 2.0 over TCP; the sensor listens on port 10940): on its
// own thread it connects, identifies the sensor (VV, PP), synchronises the clocks (TM0, five
// TM1 round trips, TM2: the sensor's 24-bit ms counter mapped onto the host clock by the
// round trip with the least delay, the counter's 4.66 h wrap unwrapped), starts continuous
// distance scans (MD, every step) and queues each scan as a sensor_msgs/LaserScan stamped
// with the sensor's time on the host clock. Parsing is engine/sensors' ScipParser: a scan
// with a bad checksum is counted and dropped. A closed or failed connection is retried
// every 0.5 s until stop(); the recorder sees the silence and the return.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "core/Result.hpp"
#include "devices/BoundedQueue.hpp"
#include "devices/SessionThread.hpp"
#include "devices/TimedScan.hpp"
#include "devices/Udp.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::devices {

using HokuyoScan = TimedLaserScan;  // arrival: the host time the reply was complete

struct HokuyoDriverSettings {
  Endpoint at{"127.0.0.1", 10940};
  std::string frameId = "laser";
  std::size_t queueCapacity = 2000;  // scans (50 s at 40 Hz)
};

class HokuyoDriver {
 public:
  explicit HokuyoDriver(HokuyoDriverSettings settings);
  ~HokuyoDriver();
  void start();
  void stop();

  BoundedQueue<HokuyoScan>& queue() { return queue_; }
  std::size_t checksumErrors() const { return checksumErrors_.load(); }
  std::size_t connections() const { return connections_.load(); }
  std::size_t scans() const { return scans_.load(); }
  double clockOffset() const { return offset_.load(); }  // host - sensor [s]
  double syncRoundTrip() const { return roundTrip_.load(); }  // [s] of the best TM1

 private:
  void session();  // one connection

  HokuyoDriverSettings settings_;
  BoundedQueue<HokuyoScan> queue_;
  std::atomic<std::size_t> checksumErrors_{0}, connections_{0}, scans_{0};
  std::atomic<double> offset_{0.0}, roundTrip_{0.0};
  SessionThread thread_;  // last: stopped before the members its sessions use go
};

}  // namespace traverse::devices
