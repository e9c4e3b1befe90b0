#include "devices/Recorder.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <sys/statvfs.h>

#include <cstdio>
#include <filesystem>
#include <thread>
#include <nlohmann/json.hpp>

#include "devices/HokuyoDriver.hpp"
#include "devices/PanTiltDriver.hpp"
#include "devices/RplidarDriver.hpp"
#include "devices/Vlp16Receiver.hpp"
#include "devices/Vlp16Scans.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/RosSerialization.hpp"
#include "io/recording/RecordingExport.hpp"
#include "sensors/VelodynePosition.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// std_msgs/String (ROS1: a uint32 length and the bytes).
constexpr const char* kStringMd5 = "992ce8a1687cec8c8bd883ec73ca41d1";
std::vector<std::uint8_t> encodeString(const std::string& text) {
  std::vector<std::uint8_t> out(4 + text.size());
  const auto n = static_cast<std::uint32_t>(text.size());
  for (std::size_t i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(n >> (8 * i));
  std::copy(text.begin(), text.end(), out.begin() + 4);
  return out;
}

std::string clockText(double t) {
  const auto secs = static_cast<std::time_t>(std::floor(t));
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char text[32];
  std::snprintf(text, sizeof text, "%02d:%02d:%06.3f UTC", tm.tm_hour, tm.tm_min,
                tm.tm_sec + (t - std::floor(t)));
  return text;
}

// Free bytes for an unprivileged writer on the file system holding `path`.
std::uint64_t freeBytes(const std::string& path) {
  std::error_code ec;
  auto dir = std::filesystem::absolute(path, ec).parent_path();
  struct statvfs v {};
  if (statvfs(dir.c_str(), &v) != 0) return ~0ull;  // unknown: do not stop for it
  return static_cast<std::uint64_t>(v.f_bavail) * v.f_frsize;
}

}  // namespace

Status RecorderSettings::validate() const {
  if (out.empty()) return Error::invalid("give the bag to write (--out)");
  if (!vlp16 && !hokuyo && rplidar.empty() && pantilt.empty()) {
    return Error::invalid("give at least one device to record (--vlp16 HOST:PORT, --hokuyo "
                          "HOST:PORT, --rplidar TTY, --pantilt TTY)");
  }
  if (!(duration >= 0.0)) return Error::invalid("the duration must be >= 0 s");
  if (!(pantiltResetSeconds >= 0.0)) return Error::invalid("the pan-tilt reset wait must be >= 0 s");
  if (!(silenceSeconds > 0.0) || !(flushSeconds > 0.0)) {
    return Error::invalid("the silence and flush times must be > 0 s");
  }
  if (queueCapacity == 0) return Error::invalid("the queue needs room for at least one packet");
  return {};
}

// A device's liveness: silent after `silenceSeconds` without data, back at the next.
struct DeviceWatch {
  std::string name;
  bool connected = false, silent = false;
  Clock::time_point last;
  double lastArrival = 0.0;
};

DeviceWatch named(const std::string& name) {
  DeviceWatch w;
  w.name = name;
  return w;
}

// Where the recording is written while it runs: the bag itself, or OUT.bag for an MCAP file.
static std::string journalPath(const std::string& out) {
  const std::string ext = ".mcap";
  const bool mcap = out.size() > ext.size() &&
                    std::equal(ext.rbegin(), ext.rend(), out.rbegin(),
                               [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); });
  return mcap ? out + ".bag" : out;
}

struct Recorder::Impl {
  RecorderSettings settings;
  BagWriter bag;
  std::unique_ptr<Vlp16Receiver> vlp16;
  std::unique_ptr<HokuyoDriver> hokuyo;
  std::unique_ptr<RplidarDriver> rplidar;
  std::unique_ptr<PanTiltDriver> pantilt;
  std::uint32_t pantiltConn = 0, packetLineConn = 0;
  DeviceWatch pantiltWatch = named("pantilt");
  std::size_t pantiltDamageSeen = 0;
  std::uint32_t packetConn = 0, eventConn = 0, scanConn = 0, rplidarConn = 0;
  DeviceWatch vlpWatch = named("vlp16"), hokuyoWatch = named("hokuyo"), rplidarWatch = named("rplidar");
  std::size_t hokuyoErrorsSeen = 0, rplidarDamageSeen = 0;
  Vlp16ScanAssembler scans;
  RecordReport report;
  const Progress* progress = &Progress::none();

  // VLP-16 stream state.
  std::uint32_t dataDropsSeen = 0, positionDropsSeen = 0;
  std::size_t queueDropsSeen = 0, badSinceEvent = 0, resyncsSeen = 0;
  std::optional<sensors::PpsStatus> pps;

  explicit Impl(BagWriter b) : bag(std::move(b)) {}

  Status event(json e, double time) {
    e["t"] = time;
    if (!e.contains("device")) e["device"] = "vlp16";
    ++report.events;
    return bag.write(eventConn, rosTime(time), encodeString(e.dump()));
  }

  Status writeScans(const std::vector<CompletedScan>& done) {
    for (const auto& s : done) {
      report.dataPackets += s.scan.packets.size();
      ++report.scans;
      TRAVERSE_TRY(bag.write(packetConn, rosTime(s.arrival), ros::encode(s.scan)));
    }
    return {};
  }

  // Data from a device: connected, or back after a silence (the gap's end).
  Status alive(DeviceWatch& w, double arrival) {
    w.connected = true;
    if (w.silent) {
      w.silent = false;
      for (auto it = report.gaps.rbegin(); it != report.gaps.rend(); ++it) {
        if (it->device == w.name && it->end == 0.0) {
          it->end = arrival;
          const double gap = arrival - it->start;
          TRAVERSE_TRY(event({{"device", w.name}, {"event", "reconnected"}, {"gap_start", it->start},
                              {"gap_end", arrival}, {"gap_s", gap}},
                             arrival));
          char text[64];
          std::snprintf(text, sizeof text, "%.2f", gap);
          progress->warn(w.name + ": data again at " + clockText(arrival) + " after a gap of " +
                         text + " s");
          break;
        }
      }
    }
    w.last = Clock::now();
    w.lastArrival = arrival;
    return {};
  }

  // True when `w` just went silent (the event is written).
  Result<bool> silence(DeviceWatch& w) {
    if (!w.connected || w.silent ||
        std::chrono::duration<double>(Clock::now() - w.last).count() <= settings.silenceSeconds) {
      return false;
    }
    w.silent = true;
    report.gaps.push_back({w.name, w.lastArrival, 0.0});
    const double now = wallNow();
    TRAVERSE_TRY(event({{"device", w.name}, {"event", "silent"}, {"gap_start", w.lastArrival},
                        {"detected_at", now}},
                       now));
    progress->warn(w.name + ": no data since " + clockText(w.lastArrival));
    return true;
  }

  Status onHokuyo(HokuyoScan& s) {
    if (!hokuyoWatch.connected) {
      TRAVERSE_TRY(event({{"device", "hokuyo"}, {"event", "connected"},
                          {"endpoint", settings.hokuyo->text()},
                          {"clock_offset", hokuyo->clockOffset()},
                          {"sync_round_trip", hokuyo->syncRoundTrip()}},
                         s.arrival));
    }
    TRAVERSE_TRY(alive(hokuyoWatch, s.arrival));
    ++report.hokuyoScans;
    return bag.write(scanConn, rosTime(s.arrival), ros::encode(s.scan));
  }

  Status onRplidar(TimedLaserScan& s) {
    if (!rplidarWatch.connected) {
      TRAVERSE_TRY(event({{"device", "rplidar"}, {"event", "connected"}, {"tty", settings.rplidar},
                          {"mode", settings.rplidarExpress ? "express" : "scan"},
                          {"info", rplidar->device()}},
                         s.arrival));
    }
    TRAVERSE_TRY(alive(rplidarWatch, s.arrival));
    ++report.rplidarScans;
    return bag.write(rplidarConn, rosTime(s.arrival), ros::encode(s.scan));
  }

  Status onPanTilt(PanTiltItem& item) {
    if (!pantiltWatch.connected) {
      TRAVERSE_TRY(event({{"device", "pantilt"}, {"event", "connected"}, {"tty", settings.pantilt},
                          {"info", pantilt->banner()}},
                         item.arrival));
    }
    TRAVERSE_TRY(alive(pantiltWatch, item.arrival));
    if (item.kind == PanTiltItem::Station) {
      ++report.pantiltStations;
      report.pantiltPoints += item.cloud.width * item.cloud.height;
      return bag.write(pantiltConn, rosTime(item.arrival), ros::encode(item.cloud));
    }
    if (item.kind == PanTiltItem::Odometry) {
      ++report.pantiltPackets;
      return bag.write(packetLineConn, rosTime(item.arrival), encodeString(item.packet));
    }
    return {};
  }

  Status watchPanTilt() {
    while (auto e = pantilt->events().pop(std::chrono::milliseconds(0))) {
      progress->warn("pantilt: " + e->detail);
      TRAVERSE_TRY(event({{"device", "pantilt"}, {"event", e->event}, {"detail", e->detail}}, e->time));
    }
    const std::size_t damage = pantilt->badChecksums() + pantilt->badLines();
    if (damage > pantiltDamageSeen) {
      TRAVERSE_TRY(event({{"device", "pantilt"}, {"event", "bad_lines"},
                          {"bad_checksums", pantilt->badChecksums()}, {"bad_lines", pantilt->badLines()}},
                         wallNow()));
      pantiltDamageSeen = damage;
    }
    auto quiet = silence(pantiltWatch);
    if (!quiet) return quiet.error();
    return {};
  }

  // The driver's own events (health, reset, motor) and its count of damaged input.
  Status watchRplidar() {
    while (auto e = rplidar->events().pop(std::chrono::milliseconds(0))) {
      json j{{"device", "rplidar"}, {"event", e->event}, {"detail", e->detail}};
      if (e->status >= 0) {
        j["status"] = e->status;
        j["error_code"] = e->errorCode;
      }
      progress->warn("rplidar: " + e->detail);
      TRAVERSE_TRY(event(j, e->time));
    }
    const std::size_t damage = rplidar->badNodes() + rplidar->badCapsules() + rplidar->skippedBytes();
    if (damage > rplidarDamageSeen) {
      TRAVERSE_TRY(event({{"device", "rplidar"}, {"event", "bad_data"},
                          {"bad_nodes", rplidar->badNodes()}, {"bad_capsules", rplidar->badCapsules()},
                          {"skipped_bytes", rplidar->skippedBytes()}},
                         wallNow()));
      rplidarDamageSeen = damage;
    }
    auto quiet = silence(rplidarWatch);
    if (!quiet) return quiet.error();
    return {};
  }

  Status onData(const Vlp16Datagram& d) {
    if (d.bytes.size() != sensors::kVelodyneDataPacketSize ||
        !sensors::readDataPacketHeader(d.bytes.data(), d.bytes.size()).ok()) {
      if (report.badPackets++ == 0) {
        progress->warn("vlp16: a datagram of " + std::to_string(d.bytes.size()) +
                       " bytes on the data port is no data packet; such datagrams are counted "
                       "and left out");
      }
      ++badSinceEvent;
      return {};
    }
    if (!vlpWatch.connected) {
      auto h = sensors::readDataPacketHeader(d.bytes.data(), d.bytes.size());
      TRAVERSE_TRY(event({{"event", "connected"}, {"endpoint", settings.vlp16->text()},
                          {"product_id", h->productId},
                          {"return_mode", sensors::returnModeName(h->returnMode)},
                          {"receive_buffer", vlp16->receiveBufferBytes()}},
                         d.arrival));
    }
    TRAVERSE_TRY(alive(vlpWatch, d.arrival));
    if (report.firstArrival == 0.0) report.firstArrival = d.arrival;
    report.lastArrival = d.arrival;
    TRAVERSE_TRY(writeScans(scans.add(d.bytes.data(), d.arrival)));
    if (scans.clock().resyncs() > resyncsSeen) {
      resyncsSeen = scans.clock().resyncs();
      TRAVERSE_TRY(event({{"event", "clock_resync"}, {"offset", scans.clock().offset()}},
                         d.arrival));
    }
    return {};
  }

  Status onPosition(const Vlp16Datagram& d) {
    auto p = sensors::decodePositionPacket(d.bytes.data(), d.bytes.size());
    if (!p) {
      ++report.badPackets;
      ++badSinceEvent;
      return {};
    }
    ++report.positionPackets;
    if (!pps || *pps != p->pps) {
      pps = p->pps;
      TRAVERSE_TRY(event({{"event", "pps"}, {"state", sensors::ppsStatusName(p->pps)},
                          {"nmea", p->nmea}},
                         d.arrival));
    }
    return {};
  }

  Status countDrops(const Vlp16Datagram& d) {
    std::uint32_t& seen = d.position ? positionDropsSeen : dataDropsSeen;
    if (d.kernelDrops > seen) {
      const std::uint32_t n = d.kernelDrops - seen;
      seen = d.kernelDrops;
      report.kernelDrops += n;
      progress->warn("vlp16: the kernel dropped " + std::to_string(n) + " packet(s)");
      TRAVERSE_TRY(event({{"event", "kernel_drops"}, {"count", n},
                          {"port", d.position ? "position" : "data"},
                          {"total", report.kernelDrops}},
                         d.arrival));
    }
    return {};
  }

  // Once per loop turn: queue drops, bad packets, checksum errors, silence.
  Status watch() {
    if (vlp16) {
      const std::size_t drops = vlp16->queue().drops();
      if (drops > queueDropsSeen) {
        const std::size_t n = drops - queueDropsSeen;
        queueDropsSeen = drops;
        report.queueDrops = drops;
        progress->warn("vlp16: " + std::to_string(n) + " packet(s) dropped: the recorder's queue "
                       "was full (the disk is too slow?)");
        TRAVERSE_TRY(event({{"event", "queue_drops"}, {"count", n}, {"total", drops}}, wallNow()));
      }
      if (badSinceEvent > 0) {
        TRAVERSE_TRY(event({{"event", "bad_packets"}, {"count", badSinceEvent},
                            {"total", report.badPackets}},
                           wallNow()));
        badSinceEvent = 0;
      }
      auto quiet = silence(vlpWatch);
      if (!quiet) return quiet.error();
      if (*quiet) TRAVERSE_TRY(writeScans(scans.finish()));
    }
    if (hokuyo) {
      const std::size_t errors = hokuyo->checksumErrors();
      if (errors > hokuyoErrorsSeen) {
        TRAVERSE_TRY(event({{"device", "hokuyo"}, {"event", "checksum_errors"},
                            {"count", errors - hokuyoErrorsSeen}, {"total", errors}},
                           wallNow()));
        hokuyoErrorsSeen = errors;
        report.hokuyoChecksumErrors = errors;
      }
      auto quiet = silence(hokuyoWatch);
      if (!quiet) return quiet.error();
    }
    if (rplidar) TRAVERSE_TRY(watchRplidar());
    if (pantilt) TRAVERSE_TRY(watchPanTilt());
    return {};
  }

  Status drain(Clock::time_point until) {
    while (Clock::now() < until) {
      bool any = false;
      if (hokuyo) {
        while (auto s = hokuyo->queue().pop(std::chrono::milliseconds(0))) {
          TRAVERSE_TRY(onHokuyo(*s));
          any = true;
        }
      }
      if (rplidar) {
        while (auto s = rplidar->queue().pop(std::chrono::milliseconds(0))) {
          TRAVERSE_TRY(onRplidar(*s));
          any = true;
        }
      }
      if (pantilt) {
        while (auto s = pantilt->queue().pop(std::chrono::milliseconds(0))) {
          TRAVERSE_TRY(onPanTilt(*s));
          any = true;
        }
      }
      if (vlp16) {
        if (auto d = vlp16->queue().pop(std::chrono::milliseconds(!hokuyo && !rplidar && !pantilt ? 20 : 2))) {
          TRAVERSE_TRY(countDrops(*d));
          TRAVERSE_TRY(d->position ? onPosition(*d) : onData(*d));
          continue;
        }
      } else if (!any) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (!any) return {};
    }
    return {};
  }
};

Result<std::unique_ptr<Recorder>> Recorder::open(const RecorderSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  std::unique_ptr<Vlp16Receiver> receiver;
  if (settings.vlp16) {
    Vlp16ReceiverSettings rs;
    rs.data = *settings.vlp16;
    rs.positionPort = settings.vlp16PositionPort;
    rs.queueCapacity = settings.queueCapacity;
    auto r = Vlp16Receiver::open(rs);
    if (!r) return r.error();
    receiver = std::move(*r);
  }
  auto bag = BagWriter::open(journalPath(settings.out));
  if (!bag) return bag.error();
  auto impl = std::make_unique<Impl>(std::move(*bag));
  impl->settings = settings;
  impl->vlp16 = std::move(receiver);
  if (impl->vlp16) {
    const auto& scanType = ros::typeInfo<msg::VelodyneScan>();
    impl->packetConn = impl->bag.addConnection("/velodyne_packets", scanType.type, scanType.md5sum,
                                               scanType.definition, "/traverse_record");
  }
  if (settings.hokuyo) {
    HokuyoDriverSettings hs;
    hs.at = *settings.hokuyo;
    impl->hokuyo = std::make_unique<HokuyoDriver>(hs);
    const auto& laser = ros::typeInfo<msg::LaserScan>();
    impl->scanConn = impl->bag.addConnection(settings.hokuyoTopic, laser.type, laser.md5sum,
                                             laser.definition, "/traverse_record");
  }
  if (!settings.rplidar.empty()) {
    RplidarDriverSettings ps;
    ps.port = settings.rplidar;
    ps.express = settings.rplidarExpress;
    ps.motor = settings.rplidarMotor;
    impl->rplidar = std::make_unique<RplidarDriver>(ps);
    const auto& laser = ros::typeInfo<msg::LaserScan>();
    impl->rplidarConn = impl->bag.addConnection(settings.rplidarTopic, laser.type, laser.md5sum,
                                                laser.definition, "/traverse_record");
  }
  if (!settings.pantilt.empty()) {
    PanTiltDriverSettings ps;
    ps.port = settings.pantilt;
    ps.resetSeconds = settings.pantiltResetSeconds;
    impl->pantilt = std::make_unique<PanTiltDriver>(ps);
    const auto& cloud = ros::typeInfo<msg::PointCloud2>();
    impl->pantiltConn = impl->bag.addConnection(settings.pantiltTopic, cloud.type, cloud.md5sum,
                                                cloud.definition, "/traverse_record");
    impl->packetLineConn = impl->bag.addConnection(settings.pantiltPacketTopic, "std_msgs/String",
                                                   kStringMd5, "string data\n", "/traverse_record");
  }
  impl->eventConn = impl->bag.addConnection("/traverse/events", "std_msgs/String", kStringMd5,
                                            "string data\n", "/traverse_record");
  return std::unique_ptr<Recorder>(new Recorder(std::move(impl)));
}

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recorder::~Recorder() = default;

std::uint16_t Recorder::vlp16Port() const { return impl_->vlp16 ? impl_->vlp16->dataPort() : 0; }
int Recorder::vlp16PositionPort() const { return impl_->vlp16 ? impl_->vlp16->positionPort() : -1; }

Result<RecordReport> Recorder::run(const Progress& progress) {
  Impl& r = *impl_;
  r.progress = &progress;
  const auto start = Clock::now();
  const double startWall = wallNow();
  json started{{"device", "recorder"}, {"event", "recording_started"}};
  if (r.vlp16) {
    r.report.receiveBuffer = r.vlp16->receiveBufferBytes();
    started["vlp16"] = r.settings.vlp16->text();
    r.vlp16->start();
  }
  if (r.hokuyo) {
    started["hokuyo"] = r.settings.hokuyo->text();
    r.hokuyo->start();
  }
  if (r.rplidar) {
    started["rplidar"] = r.settings.rplidar;
    r.rplidar->start();
  }
  if (r.pantilt) {
    started["pantilt"] = r.settings.pantilt;
    r.pantilt->start();
  }
  TRAVERSE_TRY(r.event(started, startWall));
  auto lastFlush = Clock::now();
  auto lastDiskCheck = Clock::now() - std::chrono::seconds(2);
  bool warnedWaiting = false;
  Status failure;
  for (;;) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const bool over = r.settings.duration > 0 && elapsed >= r.settings.duration;
    if (over || progress.cancelled() || (r.settings.stopRequested && r.settings.stopRequested())) {
      break;
    }
    if (r.settings.duration > 0) progress.report(elapsed / r.settings.duration, "recording");
    if (Clock::now() - lastDiskCheck >= std::chrono::seconds(1)) {
      lastDiskCheck = Clock::now();
      const std::uint64_t left = freeBytes(r.settings.out);
      if (left < r.settings.minFreeBytes) {
        r.report.stoppedForDisk = true;
        progress.warn("stopping: only " + std::to_string(left >> 20) + " MiB left on the disk of " +
                      r.settings.out + " (the limit is " +
                      std::to_string(r.settings.minFreeBytes >> 20) + " MiB)");
        failure = r.event({{"device", "recorder"}, {"event", "disk_low"}, {"free_bytes", left},
                           {"limit_bytes", r.settings.minFreeBytes}},
                          wallNow());
        break;
      }
    }
    failure = r.drain(Clock::now() + std::chrono::milliseconds(100));
    if (failure.ok()) failure = r.watch();
    if (!failure.ok()) break;
    if (!warnedWaiting && elapsed > 2.0) {
      warnedWaiting = true;
      if (r.vlp16 && !r.vlpWatch.connected) {
        progress.warn("vlp16: no packets on " + r.settings.vlp16->text() + " yet");
      }
      if (r.hokuyo && !r.hokuyoWatch.connected) {
        progress.warn("hokuyo: no scans from " + r.settings.hokuyo->text() + " yet");
      }
      if (r.rplidar && !r.rplidarWatch.connected) {
        progress.warn("rplidar: no scans from " + r.settings.rplidar + " yet");
      }
      if (r.pantilt && !r.pantiltWatch.connected) {
        progress.warn("pantilt: no lines from " + r.settings.pantilt + " yet");
      }
    }
    if (std::chrono::duration<double>(Clock::now() - lastFlush).count() >= r.settings.flushSeconds) {
      failure = r.bag.flush();
      if (!failure.ok()) break;
      lastFlush = Clock::now();
    }
  }
  if (r.vlp16) r.vlp16->stop();
  if (r.hokuyo) r.hokuyo->stop();
  if (r.rplidar) r.rplidar->stop();
  if (r.pantilt) r.pantilt->stop();
  if (failure.ok()) failure = r.drain(Clock::now() + std::chrono::milliseconds(300));  // what is queued
  if (failure.ok()) failure = r.writeScans(r.scans.finish());
  r.report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (r.vlp16) {
    r.report.queueDrops = r.vlp16->queue().drops();
    r.report.queueHighWater = r.vlp16->queue().highWater();
  }
  if (r.hokuyo) {
    r.report.queueDrops += r.hokuyo->queue().drops();
    r.report.hokuyoChecksumErrors = r.hokuyo->checksumErrors();
    r.report.hokuyoConnections = r.hokuyo->connections();
  }
  if (r.rplidar) {
    r.report.queueDrops += r.rplidar->queue().drops();
    r.report.rplidarBadNodes = r.rplidar->badNodes();
    r.report.rplidarBadCapsules = r.rplidar->badCapsules();
    r.report.rplidarSkippedBytes = r.rplidar->skippedBytes();
    r.report.rplidarSessions = r.rplidar->sessions();
    r.report.rplidarResets = r.rplidar->resets();
  }
  if (r.pantilt) {
    r.report.queueDrops += r.pantilt->queue().drops();
    r.report.pantiltBadChecksums = r.pantilt->badChecksums();
    r.report.pantiltBadLines = r.pantilt->badLines();
    r.report.pantiltLostPoints = r.pantilt->lostPoints();
    r.report.pantiltSessions = r.pantilt->sessions();
  }
  r.report.hourRollovers = r.scans.clock().hourRollovers();
  r.report.clockResyncs = r.scans.clock().resyncs();
  if (failure.ok()) {
    failure = r.event({{"device", "recorder"}, {"event", "recording_stopped"},
                       {"seconds", r.report.seconds}, {"data_packets", r.report.dataPackets},
                       {"position_packets", r.report.positionPackets}, {"scans", r.report.scans},
                       {"bad_packets", r.report.badPackets},
                       {"kernel_drops", r.report.kernelDrops},
                       {"queue_drops", r.report.queueDrops}, {"hokuyo_scans", r.report.hokuyoScans},
                       {"hokuyo_checksum_errors", r.report.hokuyoChecksumErrors},
                       {"rplidar_scans", r.report.rplidarScans},
                       {"pantilt_stations", r.report.pantiltStations},
                       {"pantilt_packets", r.report.pantiltPackets},
                       {"stopped_for_disk", r.report.stoppedForDisk},
                       {"gaps", r.report.gaps.size()}},
                      wallNow());
  }
  const Status closed = r.bag.close();
  if (!failure.ok()) return failure.error();
  if (!closed.ok()) return closed.error();
  const std::string journal = journalPath(r.settings.out);
  if (journal != r.settings.out) {
    // The MCAP file, message for message from the journal; the journal stays if that fails.
    ExportSettings es;
    es.format = "mcap";
    auto exported = exportRecording(journal, r.settings.out, es, progress);
    if (!exported) {
      return Error::io(exported.error().message + " (the recording is kept in " + journal + ")");
    }
    std::error_code ec;
    std::filesystem::remove(journal, ec);
  }
  return r.report;
}

}  // namespace traverse::devices
