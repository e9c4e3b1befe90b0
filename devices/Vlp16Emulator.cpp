#include "devices/Vlp16Emulator.hpp"
#include "devices/FaultWindow.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <random>
#include <thread>

#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sensors/PcapReader.hpp"
#include "sensors/VelodynePcap.hpp"
#include "sensors/VelodynePosition.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

Result<std::vector<EmulatedDatagram>> fromPcap(const std::string& path) {
  auto reader = sensors::PcapReader::open(path);
  if (!reader) return reader.error();
  std::vector<EmulatedDatagram> out;
  while (auto d = reader->next()) {
    const bool data = d->dstPort == sensors::kVelodyneDataPort &&
                      d->size == sensors::kVelodyneDataPacketSize;
    const bool position = d->dstPort == sensors::kVelodynePositionPort &&
                          d->size == sensors::kVelodynePositionPacketSize;
    if (!data && !position) continue;
    out.push_back({d->timeSec, position, std::vector<std::uint8_t>(d->data, d->data + d->size)});
  }
  return out;
}

Result<std::vector<EmulatedDatagram>> fromBag(const std::string& path) {
  auto bag = BagReader::open(path);
  if (!bag) return bag.error();
  const auto& type = ros::typeInfo<msg::VelodyneScan>().type;
  BagQuery q;
  for (const auto& t : bag->info().topics) {
    if (t.type == type) q.topics.insert(t.topic);
  }
  if (q.topics.empty()) return Error::format(path + " has no " + type + " topic");
  std::vector<EmulatedDatagram> out;
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    auto scan = ros::decode<msg::VelodyneScan>(m.data, m.size);
    if (!scan) return Error::format(path + ": " + scan.error().message);
    for (const auto& p : scan->packets) {
      out.push_back({p.stamp.toSec(), false, std::vector<std::uint8_t>(p.data.begin(), p.data.end())});
    }
    return {};
  });
  if (!st) return st.error();
  return out;
}

}  // namespace

Result<std::vector<EmulatedDatagram>> loadVlp16Recording(const std::string& path) {
  auto loaded = endsWith(path, ".pcap") ? fromPcap(path) : fromBag(path);
  if (!loaded) return loaded.error();
  if (loaded->empty()) return Error::format(path + " holds no VLP-16 packets");
  std::stable_sort(loaded->begin(), loaded->end(),
                   [](const EmulatedDatagram& a, const EmulatedDatagram& b) { return a.time < b.time; });
  return loaded;
}

Status Vlp16EmulatorSettings::validate() const {
  if (!isLoopback(data.host)) {
    return Error::invalid("the emulator sends to 127.0.0.1 only, not to '" + data.host + "'");
  }
  if (!(rate > 0.0 && rate <= 100.0)) return Error::invalid("the rate must be in (0, 100]");
  TRAVERSE_TRY(checkFaultWindow(silentAt, silentFor, "a silence"));
  if (!(duration >= 0.0) || !(startDelay >= 0.0)) {
    return Error::invalid("the duration and start delay must be >= 0 s");
  }
  return {};
}

void shiftVlp16Clock(std::vector<std::uint8_t>& packet, std::uint64_t shift) {
  constexpr std::size_t kStampOffset = 1200;  // a data packet's µs-past-hour stamp (LE uint32)
  constexpr std::uint64_t kMicrosPerHour = 3600ull * 1000000ull;
  if (packet.size() != 1206) return;
  std::uint8_t* p = packet.data() + kStampOffset;
  const std::uint64_t us = std::uint64_t{p[0]} | (std::uint64_t{p[1]} << 8) |
                           (std::uint64_t{p[2]} << 16) | (std::uint64_t{p[3]} << 24);
  const auto stamp = static_cast<std::uint32_t>((us + shift) % kMicrosPerHour);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(stamp >> (8 * i));
}

Result<Vlp16EmulatorReport> runVlp16Emulator(const std::vector<EmulatedDatagram>& recording,
                                             const Vlp16EmulatorSettings& s,
                                             const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  auto data = UdpSender::open(s.data);
  if (!data) return data.error();
  std::optional<UdpSender> position;
  if (s.positionPort >= 0) {
    Endpoint to = s.data;
    to.port = static_cast<std::uint16_t>(s.positionPort);
    auto p = UdpSender::open(to);
    if (!p) return p.error();
    position.emplace(std::move(*p));
  }
  Vlp16EmulatorReport report;
  if (recording.empty()) return report;
  std::mt19937_64 random(s.seed);
  const double first = recording.front().time;
  const auto start = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(s.startDelay));
  std::size_t dataSeen = 0;
  const std::size_t total = recording.size();
  // With `repeat`, play k starts one packet interval after play k-1's last packet, and its
  // data packets' µs stamps are moved on by k play lengths (the sensor's clock runs on).
  const double span = recording.back().time - first;
  const double play = span + (total > 1 ? span / static_cast<double>(total - 1) : 0.0);
  std::vector<std::uint8_t> moved;
  for (std::size_t i = 0; s.repeat || i < total; ++i) {
    const std::size_t round = i / total;
    const auto& d = recording[i % total];
    const double at = static_cast<double>(round) * play + (d.time - first);  // [s] into the stream
    if (s.duration > 0 && at > s.duration) break;
    if ((s.stop && s.stop()) || progress.cancelled()) break;
    const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(at / s.rate));
    std::this_thread::sleep_until(due);
    report.worstLateness =
        std::max(report.worstLateness, std::chrono::duration<double>(Clock::now() - due).count());
    if (i % 1000 == 0) {
      progress.report(static_cast<double>(i % total) / total, "sending VLP-16 packets");
    }
    if (inFaultWindow(at, s.silentAt, s.silentFor)) {
      ++report.silenced;
      continue;
    }
    if (d.position) {
      if (!position || round > 0) continue;  // their GPS times would repeat
      TRAVERSE_TRY(position->send(d.bytes.data(), d.bytes.size()));
      ++report.positionPackets;
      continue;
    }
    ++dataSeen;
    const std::vector<std::uint8_t>* bytes = &d.bytes;
    if (round > 0) {
      moved = d.bytes;
      shiftVlp16Clock(moved, static_cast<std::uint64_t>(std::llround(round * play * 1e6)));
      bytes = &moved;
    }
    if (s.badEvery > 0 && dataSeen % s.badEvery == 0) {
      auto broken = *bytes;
      broken[0] = 0x00;  // block 0's 0xFFEE flag
      TRAVERSE_TRY(data->send(broken.data(), broken.size()));
      ++report.bad;
    } else {
      TRAVERSE_TRY(data->send(bytes->data(), bytes->size()));
      ++report.dataPackets;
    }
    if (s.garbageEvery > 0 && dataSeen % s.garbageEvery == 0) {
      std::vector<std::uint8_t> junk(1 + random() % 1400);
      for (auto& b : junk) b = static_cast<std::uint8_t>(random());
      TRAVERSE_TRY(data->send(junk.data(), junk.size()));
      ++report.garbage;
    }
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace traverse::devices
