#include "devices/recorder/Vlp16Session.hpp"

#include <nlohmann/json.hpp>

#include "io/messages/RosSerialization.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::devices {

using nlohmann::json;

Result<std::unique_ptr<Vlp16Session>> Vlp16Session::open(const RecorderSettings& settings) {
  Vlp16ReceiverSettings rs;
  rs.data = *settings.vlp16;
  rs.positionPort = settings.vlp16PositionPort;
  rs.queueCapacity = settings.queueCapacity;
  auto r = Vlp16Receiver::open(rs);
  if (!r) return r.error();
  return std::unique_ptr<Vlp16Session>(new Vlp16Session(std::move(*r)));
}

Vlp16Session::Vlp16Session(std::unique_ptr<Vlp16Receiver> receiver)
    : receiver_(std::move(receiver)) {}

void Vlp16Session::attach(SessionBag& bag) {
  bag_ = &bag;
  const auto& scanType = ros::typeInfo<msg::VelodyneScan>();
  packetConn_ =
      bag.addConnection("/velodyne_packets", scanType.type, scanType.md5sum, scanType.definition);
}

void Vlp16Session::start(json& started) {
  bag_->report().receiveBuffer = receiver_->receiveBufferBytes();
  started["vlp16"] = bag_->settings().vlp16->text();
  receiver_->start();
}

Result<bool> Vlp16Session::pump(std::chrono::milliseconds wait) {
  auto d = receiver_->queue().pop(wait);
  if (!d) return false;
  TRAVERSE_TRY(countDrops(*d));
  TRAVERSE_TRY(d->position ? onPosition(*d) : onData(*d));
  return true;
}

Status Vlp16Session::writeScans(const std::vector<CompletedScan>& done) {
  auto& report = bag_->report();
  for (const auto& s : done) {
    // A revolution begun while paused is not written either (its record time is its last
    // packet's arrival, after the resume; its first packet's firing is in the pause).
    const bool paused = bag_->pausedAt(s.arrival) ||
                        (!s.scan.packets.empty() && bag_->pausedAt(s.scan.packets.front().stamp.toSec()));
    if (paused) {
      bag_->tap(packetConn_, s.arrival, ros::encode(s.scan));
      ++report.pausedMessages;
      continue;
    }
    report.dataPackets += s.scan.packets.size();
    ++report.scans;
    TRAVERSE_TRY(bag_->write(packetConn_, s.arrival, ros::encode(s.scan)));
  }
  return {};
}

Status Vlp16Session::onData(const Vlp16Datagram& d) {
  auto& report = bag_->report();
  if (d.bytes.size() != sensors::kVelodyneDataPacketSize ||
      !sensors::readDataPacketHeader(d.bytes.data(), d.bytes.size()).ok()) {
    if (report.badPackets++ == 0) {
      bag_->progress().warn("vlp16: a datagram of " + std::to_string(d.bytes.size()) +
                            " bytes on the data port is no data packet; such datagrams are "
                            "counted and left out");
    }
    ++badSinceEvent_;
    return {};
  }
  TRAVERSE_TRY(bag_->arrived(
      watch_,
      [&] {
        auto h = sensors::readDataPacketHeader(d.bytes.data(), d.bytes.size());
        return nlohmann::json{{"endpoint", bag_->settings().vlp16->text()},
                              {"product_id", h->productId},
                              {"return_mode", sensors::returnModeName(h->returnMode)},
                              {"receive_buffer", receiver_->receiveBufferBytes()}};
      },
      d.arrival));
  if (report.firstArrival == 0.0) report.firstArrival = d.arrival;
  report.lastArrival = d.arrival;
  TRAVERSE_TRY(writeScans(scans_.add(d.bytes.data(), d.arrival)));
  if (scans_.clock().resyncs() > resyncsSeen_) {
    resyncsSeen_ = scans_.clock().resyncs();
    TRAVERSE_TRY(bag_->event(
        {{"device", "vlp16"}, {"event", "clock_resync"}, {"offset", scans_.clock().offset()}},
        d.arrival));
  }
  return {};
}

Status Vlp16Session::onPosition(const Vlp16Datagram& d) {
  auto& report = bag_->report();
  auto p = sensors::decodePositionPacket(d.bytes.data(), d.bytes.size());
  if (!p) {
    ++report.badPackets;
    ++badSinceEvent_;
    return {};
  }
  ++report.positionPackets;
  if (!pps_ || *pps_ != p->pps) {
    pps_ = p->pps;
    TRAVERSE_TRY(bag_->event({{"device", "vlp16"},
                              {"event", "pps"},
                              {"state", sensors::ppsStatusName(p->pps)},
                              {"nmea", p->nmea}},
                             d.arrival));
  }
  return {};
}

Status Vlp16Session::countDrops(const Vlp16Datagram& d) {
  std::uint32_t& seen = d.position ? positionDropsSeen_ : dataDropsSeen_;
  if (d.kernelDrops > seen) {
    auto& report = bag_->report();
    const std::uint32_t n = d.kernelDrops - seen;
    seen = d.kernelDrops;
    report.kernelDrops += n;
    bag_->progress().warn("vlp16: the kernel dropped " + std::to_string(n) + " packet(s)");
    TRAVERSE_TRY(bag_->event({{"device", "vlp16"},
                              {"event", "kernel_drops"},
                              {"count", n},
                              {"port", d.position ? "position" : "data"},
                              {"total", report.kernelDrops}},
                             d.arrival));
  }
  return {};
}

Status Vlp16Session::watch() {
  auto& report = bag_->report();
  const std::size_t drops = receiver_->queue().drops();
  if (drops > queueDropsSeen_) {
    const std::size_t n = drops - queueDropsSeen_;
    queueDropsSeen_ = drops;
    bag_->progress().warn("vlp16: " + std::to_string(n) +
                          " packet(s) dropped: the recorder's "
                          "queue was full (the disk is too slow?)");
    TRAVERSE_TRY(
        bag_->event({{"device", "vlp16"}, {"event", "queue_drops"}, {"count", n}, {"total", drops}},
                    wallNow()));
  }
  if (badSinceEvent_ > 0) {
    TRAVERSE_TRY(bag_->event({{"device", "vlp16"},
                              {"event", "bad_packets"},
                              {"count", badSinceEvent_},
                              {"total", report.badPackets}},
                             wallNow()));
    badSinceEvent_ = 0;
  }
  auto quiet = bag_->silence(watch_);
  if (!quiet) return quiet.error();
  if (*quiet) TRAVERSE_TRY(writeScans(scans_.finish()));
  return {};
}

std::string Vlp16Session::notHeardFrom() const {
  return watch_.connected ? "" : "vlp16: no packets on " + bag_->settings().vlp16->text() + " yet";
}

void Vlp16Session::addTotals(RecordReport& report) const {
  report.queueDrops += receiver_->queue().drops();
  report.queueHighWater = receiver_->queue().highWater();
  report.hourRollovers = scans_.clock().hourRollovers();
  report.clockResyncs = scans_.clock().resyncs();
}

}  // namespace traverse::devices
