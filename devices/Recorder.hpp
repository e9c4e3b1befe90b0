#pragma once
// The crash-safe session recorder behind `traverse record` (and, next, the window's Acquire
// workspace). Devices' receiving threads fill bounded queues; the recorder's thread (the
// caller of run()) drains them into a ROS bag v2.0:
//   /velodyne_packets  velodyne_msgs/VelodyneScan, one message per revolution, packets
//                      byte for byte as received, stamped with their first firing on the
//                      host clock (sensors::VelodyneClock), record time = the kernel arrival
//                      of the scan's last packet
//   /scan              sensor_msgs/LaserScan from a Hokuyo (SCIP 2.0 over TCP), stamped with
//                      the sensor's clock on the host's (TM sync), record time = arrival
//   /scan_horizontal   sensor_msgs/LaserScan from an RPLidar A1 (serial), in the form of a
//                      simulated rover-2d session's (RplidarDriver.hpp), record time = arrival
//   /pantilt/points    sensor_msgs/PointCloud2 per station from a pan-tilt LiDAR-Lite
//                      (serial 9600), in the form of a simulated static-pantilt session's
//                      (PanTiltDriver.hpp), record time = arrival of the station's E line
//   /odometry_packets  std_msgs/String "O,<cm>,<deg>" per odometry packet of the pan-tilt
//                      platform, record time = arrival (what the pantilt SLAM dead-reckons)
//   /camera/<name>/image_raw/compressed  sensor_msgs/CompressedImage (JPEG) per frame of a
//                      webcam, a video file or a stream (Webcam.hpp), stamped at its grab on
//                      the host clock, frame camera_<name>: front and back as the simulator
//                      writes the backpack's cameras (what the SLAM's image pairs come from)
//   /traverse/events   std_msgs/String, one JSON object per event: recording_started,
//                      connected, silent (gap_start, detected_at), reconnected (gap_start,
//                      gap_end, gap_s), kernel_drops, queue_drops, bad_packets, pps,
//                      clock_resync, health_warning / health_error / reset / motor
//                      (RPLidar), device_reset / points_lost / station_lost / no_banner /
//                      bad_lines (pan-tilt), ended / lost / reopened / bad_frames
//                      (webcams), marker (Recorder::mark: a label), paused / resumed
//                      (Recorder::pause: resumed with paused_s), recording_stopped (the
//                      totals)
// Crash safety: the open chunk is closed and flushed every `flushSeconds` of wall time, so
// a kill -9 or a power cut loses at most that much (plus the scan being assembled, at most
// one revolution); `traverse bag reindex` indexes what was written.
// Each device's part (its driver, topics, events and totals) is a DeviceSession in
// devices/recorder/, over the SessionBag they share (the bag, the events, the liveness).
// A device silent for `silenceSeconds` is reported (Progress::warn and an event) within
// silenceSeconds + 0.1 s, and its return as a reconnection with the gap's start and end.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/SerialPort.hpp"
#include "devices/Udp.hpp"

namespace traverse::devices {

// One camera of the recording: a V4L2 device ("0", "/dev/video0"), a video file or a URL,
// and the name its topic and frame take ("front", "back": letters, digits and _).
struct WebcamInput {
  std::string source;
  std::string name;
};
std::string webcamTopic(const std::string& name);  // "/camera/<name>/image_raw/compressed"
bool isWebcamName(const std::string& name);        // a letter, then letters, digits and _
// The name of the index-th camera given none: front, back, camera3, camera4, ...
std::string defaultWebcamName(std::size_t index);

struct RecorderSettings {
  // The recording to write: a ROS 1 bag, or an MCAP file (a name ending in .mcap). An MCAP
  // recording is journalled crash-safely to OUT.bag while it runs and written as MCAP at a
  // clean stop (the bag then removed); after a crash OUT.bag holds it (`traverse bag
  // reindex`, then `traverse convert` or the SLAM read it as is).
  std::string out;
  double duration = 0.0;           // [s] of wall time; 0: until stopRequested() or cancel
  std::optional<Endpoint> vlp16;   // where to listen for the VLP-16's data packets
  int vlp16PositionPort = 8308;    // on the same host; -1: none
  std::optional<Endpoint> hokuyo;  // a SCIP 2.0 sensor's TCP address
  std::string hokuyoTopic = "/scan";
  std::string rplidar;             // an RPLidar A1's tty (empty: none)
  bool rplidarExpress = false;     // EXPRESS_SCAN capsules instead of SCAN nodes
  std::string rplidarTopic = "/scan_horizontal";
  // The RPLidar's motor switch (default: the tty's DTR line; a test's own on a pty).
  std::function<std::unique_ptr<MotorControl>(SerialPort&)> rplidarMotor;
  std::string pantilt;             // a pan-tilt LiDAR-Lite's tty (empty: none)
  std::string pantiltTopic = "/pantilt/points";
  std::string pantiltPacketTopic = "/odometry_packets";
  double pantiltResetSeconds = 2.5;  // [s] the driver waits for the Arduino's boot banner
  std::vector<WebcamInput> webcams;  // names unique
  int webcamQuality = 85;          // JPEG quality 1..100 (the simulator's cameras: 85)
  double silenceSeconds = 1.0;     // [s] without packets = silent
  double flushSeconds = 0.5;       // [s] of wall time between chunk flushes
  std::size_t queueCapacity = 30000;  // datagrams between receiver and writer
  // Recording stops cleanly (a disk_low event, the bag closed) when the disk holding `out`
  // has less free space than this, checked every second. [bytes]
  std::uint64_t minFreeBytes = 256ull << 20;
  std::function<bool()> stopRequested;  // polled every 100 ms (a signal handler's flag)
  // Live taps (a window's live view and device status), called on the recorder's thread:
  // keep them quick and copy what is needed. onMessage sees every message as it is written
  // (topic, record time [s since 1970], the ROS1-serialised bytes), onEvent every
  // /traverse/events message (its JSON text, with "device", "event" and "t").
  std::function<void(const std::string& topic, double time,
                     const std::vector<std::uint8_t>& data)> onMessage;
  std::function<void(const std::string& eventJson)> onEvent;
  // The devices connected, watched and tapped as in a recording, but no bag written (`out`
  // is not needed): what a live view shows before Record.
  bool monitorOnly = false;
  Status validate() const;
};

struct RecordedGap {
  std::string device;  // "vlp16", "hokuyo", "rplidar", "pantilt", "webcam_<name>"
  double start = 0.0;  // [s] arrival of the last packet before the silence
  double end = 0.0;    // [s] arrival of the first packet after it; 0 while still silent
};

struct RecordedCamera {
  std::string name, source, topic;
  std::size_t frames = 0;     // CompressedImages written
  std::size_t grabbed = 0;    // frames the camera delivered
  std::size_t drops = 0;      // dropped for a full queue (encoder's or recorder's), counted
  std::size_t badFrames = 0;  // grabbed but not decodable or encodable
  std::size_t openings = 0;   // 1 + times a lost camera was opened again
  int width = 0, height = 0;  // [px] as opened
  double rate = 0.0;          // [Hz] a file's pace or a device's announced rate (0: unknown)
};

struct RecordReport {
  std::size_t dataPackets = 0;      // data packets written
  std::size_t positionPackets = 0;  // position packets received (state kept in events)
  std::size_t scans = 0;            // VelodyneScan messages written
  std::size_t badPackets = 0;       // datagrams that are no data packet (not recorded)
  std::size_t kernelDrops = 0;      // datagrams the kernel dropped (SO_RXQ_OVFL)
  std::size_t queueDrops = 0;       // messages dropped because a queue was full (all devices)
  std::size_t events = 0;           // /traverse/events messages
  std::size_t markers = 0;          // marker events (Recorder::mark)
  std::size_t pausedMessages = 0;   // messages kept out of the bag by a pause
  double pausedSeconds = 0.0;       // [s] of wall time paused (Recorder::pause .. resume)
  std::size_t queueHighWater = 0;   // most datagrams waiting at once
  std::size_t hourRollovers = 0, clockResyncs = 0;
  std::size_t hokuyoScans = 0;          // LaserScans written
  std::size_t hokuyoChecksumErrors = 0; // scans dropped for a bad checksum
  std::size_t hokuyoConnections = 0;    // TCP connections made (1 + reconnection attempts)
  std::size_t rplidarScans = 0;         // LaserScans written
  std::size_t rplidarBadNodes = 0, rplidarBadCapsules = 0, rplidarSkippedBytes = 0;
  std::size_t rplidarSessions = 0, rplidarResets = 0;  // tty opened; RESETs for a health error
  std::size_t pantiltStations = 0, pantiltPoints = 0, pantiltPackets = 0;  // written
  std::size_t pantiltBadChecksums = 0, pantiltBadLines = 0, pantiltLostPoints = 0;
  std::size_t pantiltSessions = 0;  // tty opened
  int receiveBuffer = 0;            // [bytes] granted by the kernel
  double seconds = 0.0;             // [s] wall time recorded
  bool stoppedForDisk = false;      // stopped because the disk was nearly full
  double firstArrival = 0.0, lastArrival = 0.0;  // [s] of the data packets
  std::vector<RecordedGap> gaps;
  std::vector<RecordedCamera> cameras;  // in settings.webcams order
};

class Recorder {
 public:
  // Opens the bag and binds the devices' sockets (so the ports are known before run()).
  static Result<std::unique_ptr<Recorder>> open(const RecorderSettings& settings);
  ~Recorder();

  std::uint16_t vlp16Port() const;      // the bound data port (useful with port 0); 0: none
  int vlp16PositionPort() const;        // -1 when none

  // Records until the duration is over, stopRequested(), progress is cancelled or the disk
  // is nearly full (a clean stop in every case), then closes the bag. An Io error when the bag cannot be written.
  Result<RecordReport> run(const Progress& progress = Progress::none());

  // A marker event ({"event": "marker", "label": label}) stamped now, written by run()'s
  // loop within 0.1 s (or at its stop). Thread-safe: any thread may call it while run() runs.
  void mark(const std::string& label);
  // Pause: from now until resume() no message is written (the devices stay connected and
  // watched, the live taps go on; a VLP-16 revolution begun in the pause is left out too),
  // and a `paused` event now; resume() writes a `resumed` event with the pause's `paused_s`.
  // The events are written by run()'s loop within 0.1 s. False when already paused (for
  // pause) or not paused (for resume). Thread-safe. A stop while paused ends the pause at
  // the stop.
  bool pause();
  bool resume();
  bool paused() const;

  struct Impl;

 private:
  explicit Recorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::devices
