#pragma once
// A recording of the VLP-16 emulator with the simulated session's IMU added, moved onto the
// host clock: the recorder drives no IMU yet, and the backpack SLAM is compared with the
// simulator's own bag (which has one) on the same inputs. Shared by the devices tests and
// bench_record.
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::test {

// Writes `out`: every /velodyne_packets message of `recording` and every /imu message of
// `sessionBag` with its record time and header stamp moved by `offset` [s].
Status addSessionImu(const std::string& recording, const std::string& sessionBag, double offset,
                     const std::string& out);

// Writes `out`: every message of `sessionBag` but those on `topic`, and `scans` on `topic`
// in their place, each recorded at its stamp + scan_time (as the simulator writes them): a
// session whose horizontal scanner went through a device and its driver, the rest as
// simulated, so a SLAM of it is compared with the SLAM of the session's own bag.
Status replaceLaserScans(const std::string& sessionBag, const std::string& topic,
                         const std::vector<msg::LaserScan>& scans, const std::string& out);

// The first packet stamp of each /velodyne_packets scan of `bag` [s], and the bag's start.
struct ScanStamps {
  std::vector<double> firstPacket;
  double bagStart = 0.0;
};
Result<ScanStamps> scanStamps(const std::string& bag);

}  // namespace traverse::test
