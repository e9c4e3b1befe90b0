#pragma once
// The Slamtec RPLidar A1 driver (serial, 115200 8N1): on its own thread it opens the tty,
// starts the motor (DTR, through MotorControl), stops any scan in progress, asks GET_HEALTH
// (0 good; 1 warning: an event, and on; 2 error: an event, RESET, and health asked again —
// still 2 and the session is given up and retried), GET_INFO and GET_SAMPLERATE, then starts
// SCAN (or EXPRESS_SCAN) and turns each whole 360° revolution (cut at the start flag, or the
// wrap to 0 in express mode) into a sensor_msgs/LaserScan in the form the simulator writes
// for rover-2d's /scan_horizontal: frame `frameId`, `beams` beams counter-clockwise from
// angle_min = -pi (the A1's clockwise angle θ is the counter-clockwise -θ; each sample goes
// to the nearest beam, the first return kept), ranges [m] with no return = +inf, intensities
// the node's quality (0 in express mode, which carries none), scan_time = the revolution's
// samples times the sample period of GET_SAMPLERATE, time_increment = scan_time / beams.
// The stamp is the host time of the revolution's first sample: sample n of a session was
// measured at t0 + n * period (the ranging core's fixed period), t0 the least of
// arrival - n * period over the last 10 s of reads, so a late read (a busy host) does not
// move it; a sample lost on the line shifts later stamps by one period. The first express
// revolution of a session (begun wherever the capsules began) is not published.
// Parsing is engine/sensors' RplidarParser: damaged nodes, bad capsules and stray bytes are
// counted and never end the stream. A line that hangs up or stays silent for
// `silenceSeconds` while scanning is closed and opened again every 0.2 s until stop(); the
// recorder sees the gap and the return.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "devices/BoundedQueue.hpp"
#include "devices/SerialPort.hpp"
#include "devices/SessionThread.hpp"
#include "devices/TimedScan.hpp"
#include "sensors/Rplidar.hpp"

namespace traverse::devices {

struct RplidarDriverSettings {
  std::string port;  // the tty (/dev/ttyUSB0, an emulator's pty or link)
  int baud = 115200;
  bool express = false;  // EXPRESS_SCAN capsules instead of SCAN nodes
  std::string frameId = "laser_horizontal";
  int beams = 360;                          // LaserScan beams per revolution
  double rangeMin = 0.15, rangeMax = 12.0;  // [m] the A1's data sheet
  double silenceSeconds = 1.0;              // [s] without a byte while scanning: reopen the line
  double replySeconds = 0.5;                // [s] to wait for a reply to a request
  std::size_t queueCapacity = 2000;         // scans (6 min at 5.5 Hz)
  // The motor switch of an opened port (default: its DTR line).
  std::function<std::unique_ptr<MotorControl>(SerialPort&)> motor;
};

// Something the recorder writes to /traverse/events: health_warning, health_error (status,
// error code), reset (the status after it), motor (why it cannot be switched).
struct RplidarEvent {
  std::string event, detail;
  int status = -1;
  int errorCode = 0;
  double time = 0.0;  // [s since 1970]
};

class RplidarDriver {
 public:
  explicit RplidarDriver(RplidarDriverSettings settings);
  ~RplidarDriver();
  void start();
  void stop();

  BoundedQueue<TimedLaserScan>& queue() { return queue_; }
  BoundedQueue<RplidarEvent>& events() { return events_; }
  std::size_t badNodes() const { return badNodes_.load(); }        // damaged SCAN nodes
  std::size_t badCapsules() const { return badCapsules_.load(); }  // express checksum errors
  std::size_t skippedBytes() const { return skipped_.load(); }     // stray bytes
  std::size_t sessions() const { return sessions_.load(); }        // times the line was opened
  std::size_t resets() const { return resets_.load(); }
  std::size_t scans() const { return scans_.load(); }
  std::string device() const;  // "model 0x18, firmware 1.29, hardware 7, serial ..." once known

 private:
  struct Line;  // an open serial line and its parser
  void session();
  std::optional<double> prepare(Line& line);  // health, info, sample period [µs]; scan started
  void stream(Line& line, double period);     // revolutions until silence, hang-up or stop()
  void report(RplidarEvent e);
  TimedLaserScan toLaserScan(const std::vector<sensors::RplidarNode>& nodes, double stamp,
                             double period, std::uint32_t seq, double arrival) const;

  RplidarDriverSettings settings_;
  BoundedQueue<TimedLaserScan> queue_;
  BoundedQueue<RplidarEvent> events_{256};
  std::atomic<std::size_t> badNodes_{0}, badCapsules_{0}, skipped_{0}, sessions_{0}, resets_{0},
      scans_{0};
  mutable std::mutex mutex_;
  std::string device_;
  bool motorReported_ = false;
  SessionThread thread_;  // last: stopped before the members its sessions use go
};

}  // namespace traverse::devices
