#pragma once
// The pan-tilt LiDAR-Lite scanner's driver (seed 001's Arduino, 9600 8N1, the line protocol
// of sensors/PanTilt.hpp). On its own thread it opens the tty, waits for the R banner (an
// Uno resets when its port is opened and boots for ~2 s; at most `resetSeconds`, then on
// without it), turns scan and odometry modes on (M,SO) and arms the first station (G). Each
// station's P lines between S and E become one sensor_msgs/PointCloud2 in the form the
// simulator writes for static-pantilt's /pantilt/points: frame `frameId`, fields x y z
// intensity [m] (the range [cm], pan and tilt [0.01 deg] turned into a point, intensity the
// signal strength), header.seq the station's number, stamp the host time its S line
// arrived; the next station is armed after every E. An O line becomes the packet text
// "O,<cm>,<deg>" the simulator writes to /odometry_packets (and the pantilt SLAM reads),
// stamped with its arrival. Any line keeps the device alive; a heartbeat between stations
// sends M,SO and G again (at most once a second: commands sent while the device was stalled
// are lost).
// Lines with a bad checksum or a malformed body are counted and skipped; an E whose count
// differs from the points received is an event (points_lost), the station still published.
// A banner mid-stream (the Uno rebooted) is an event and the modes are sent again. A line
// that hangs up or stays silent for `silenceSeconds` is closed and opened again every 0.2 s
// until stop(); a station in progress is then lost (an event).
#include <atomic>
#include <mutex>
#include <string>

#include "devices/BoundedQueue.hpp"
#include "devices/SerialPort.hpp"
#include "devices/SessionThread.hpp"
#include "devices/TimedScan.hpp"
#include "io/messages/Messages.hpp"
#include "sensors/PanTilt.hpp"

namespace traverse::devices {

struct PanTiltDriverSettings {
  std::string port;  // the tty (/dev/ttyACM0, an emulator's pty or link)
  int baud = sensors::kPanTiltBaud;
  std::string frameId = "pantilt";
  double resetSeconds = 2.5;    // [s] to wait for the banner after opening the line
  double silenceSeconds = 1.5;  // [s] without a line (the device sends H every 0.5 s): reopen
  std::size_t queueCapacity = 2000;
};

// What the driver hands the recorder, in arrival order.
struct PanTiltItem {
  enum Kind { Station, Odometry, Alive } kind = Alive;
  msg::PointCloud2 cloud;  // Station
  std::string packet;      // Odometry: "O,352.0,90.0"
  double arrival = 0.0;    // [s since 1970] host time of the line (E for a station)
};

// connected (the banner), device_reset, points_lost, station_lost, no_banner.
struct PanTiltEvent {
  std::string event, detail;
  double time = 0.0;  // [s since 1970]
};

class PanTiltDriver {
 public:
  explicit PanTiltDriver(PanTiltDriverSettings settings);
  ~PanTiltDriver();
  void start();
  void stop();

  BoundedQueue<PanTiltItem>& queue() { return queue_; }
  BoundedQueue<PanTiltEvent>& events() { return events_; }
  std::size_t badChecksums() const { return badSums_.load(); }
  std::size_t badLines() const { return badLines_.load(); }
  std::size_t sessions() const { return sessions_.load(); }  // times the line was opened
  std::size_t stations() const { return stations_.load(); }
  std::size_t points() const { return points_.load(); }  // in published stations
  std::size_t packets() const { return packets_.load(); }
  std::size_t lostPoints() const { return lost_.load(); }  // E's count minus points received
  std::string banner() const;

 private:
  struct Line;
  void session();
  void handle(Line& line, const sensors::PanTiltMessage& m, double arrival);
  void report(PanTiltEvent e);

  PanTiltDriverSettings settings_;
  BoundedQueue<PanTiltItem> queue_;
  BoundedQueue<PanTiltEvent> events_{256};
  std::atomic<std::size_t> badSums_{0}, badLines_{0}, sessions_{0}, stations_{0}, points_{0},
      packets_{0}, lost_{0};
  mutable std::mutex mutex_;
  std::string banner_;
  SessionThread thread_;  // last: stopped before the members its sessions use go
};

}  // namespace traverse::devices
