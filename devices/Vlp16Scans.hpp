#pragma once
// Groups a live stream of Velodyne data packets into velodyne_msgs/VelodyneScan messages,
// one per revolution, as the simulator writes /velodyne_packets (and the ROS velodyne
// driver with a cut angle of 0°): a packet whose first block's azimuth is below the
// previous packet's starts a new scan. A scan is also cut after `maxPackets` (a stream
// whose azimuth never wraps) and by finish() (the device went silent, the session ends).
// Each packet is stamped with its first firing on the host clock (sensors::VelodyneClock)
// when its scan is handed out: scans completed while the clock settles (its first second)
// are held until it has, so every scan of a steady stream is stamped with the same offset.
// The scan's header stamp is its last packet's. Pure; not thread-safe.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/messages/Messages.hpp"
#include "sensors/VelodyneClock.hpp"

namespace traverse::devices {

struct CompletedScan {
  msg::VelodyneScan scan;
  double arrival = 0.0;  // [s] host arrival of its last packet (the bag's record time)
};

class Vlp16ScanAssembler {
 public:
  explicit Vlp16ScanAssembler(std::string frameId = "velodyne", std::size_t maxPackets = 400)
      : frameId_(std::move(frameId)), maxPackets_(maxPackets) {}

  // `data` is a well-formed 1206-byte data packet (checked by the caller). Returns the
  // scans ready to be written (usually none, one when this packet closed a scan, several
  // when the clock has just settled).
  std::vector<CompletedScan> add(const std::uint8_t* data, double arrival);
  // Closes the open scan; returns it with every held one.
  std::vector<CompletedScan> finish();

  const sensors::VelodyneClock& clock() const { return clock_; }

 private:
  std::string frameId_;
  std::size_t maxPackets_;
  void close();
  std::vector<CompletedScan> release(bool all);

  sensors::VelodyneClock clock_;
  msg::VelodyneScan open_;
  std::vector<double> openTimes_;  // [s] unwrapped sensor time per packet of open_
  struct Held {
    CompletedScan scan;
    std::vector<double> times;
  };
  std::vector<Held> held_;
  double lastArrival_ = 0.0;
  int previousAzimuth_ = -1;
  std::uint32_t seq_ = 0;
};

}  // namespace traverse::devices
