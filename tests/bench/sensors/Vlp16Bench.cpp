// Velodyne decode throughput: the data packets of each real capture, held in memory and
// decoded repeatedly (packets only, and with sweep assembly), plus whole-pcap decoding.
// Usage: sensors_bench [seconds-per-case, default 2] ; TRAVERSE_SHARED_DATA overrides the
// data folder.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "sensors/PcapReader.hpp"
#include "sensors/VelodynePcap.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace {

using namespace traverse::sensors;
using Clock = std::chrono::steady_clock;

std::string dataDir() {
  const char* env = std::getenv("TRAVERSE_SHARED_DATA");
  return env ? env : TRAVERSE_SHARED_DATA_DEFAULT;
}

std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

struct Packet {
  std::vector<std::uint8_t> bytes;
  double time;
};

std::vector<Packet> dataPackets(const std::vector<std::uint8_t>& pcap) {
  std::vector<Packet> out;
  auto r = PcapReader::fromMemory(pcap);
  if (!r) return out;
  while (auto d = r->next()) {
    if (d->dstPort == kVelodyneDataPort && d->size == kVelodyneDataPacketSize) {
      out.push_back({std::vector<std::uint8_t>(d->data, d->data + d->size), d->timeSec});
    }
  }
  return out;
}

void benchPackets(const char* name, const std::vector<Packet>& packets, double seconds,
                  bool sweeps) {
  Vlp16Decoder decoder;
  std::size_t nPackets = 0, nPoints = 0;
  const auto start = Clock::now();
  double elapsed = 0, offset = 0;
  while (elapsed < seconds) {
    for (const auto& p : packets) {
      if (sweeps) {
        auto done = decoder.addPacket(p.bytes.data(), p.bytes.size(), p.time + offset);
        if (done) {
          for (const auto& s : *done) nPoints += s.cloud.size();
        }
      } else {
        auto r = decoder.decodePacket(p.bytes.data(), p.bytes.size());
        if (r) nPoints += r->size();
      }
    }
    nPackets += packets.size();
    offset += 1.0;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  std::printf("%-26s %-14s %10.0f packets/s %8.2f M points/s\n", name,
              sweeps ? "with sweeps" : "packets only", nPackets / elapsed,
              nPoints / elapsed / 1e6);
}

void benchPcap(const char* name, const std::vector<std::uint8_t>& pcap, double seconds) {
  std::size_t files = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    auto cap = decodeVelodynePcap(pcap, name);
    if (!cap) break;
    ++files;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  std::printf("%-26s %-14s %10.1f MB/s (%zu decodes)\n", name, "whole pcap",
              files * pcap.size() / elapsed / 1e6, files);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  for (const char* file : {"vlp16_gps_mrpt.pcap", "vlp16_pid0x21_rlu.pcap", "hdl32e_mrpt.pcap"}) {
    const auto pcap = fileBytes(dataDir() + "/velodyne/" + file);
    const auto packets = dataPackets(pcap);
    if (packets.empty()) {
      std::fprintf(stderr, "sensors_bench: cannot read %s\n", file);
      return 1;
    }
    benchPackets(file, packets, seconds, false);
    benchPackets(file, packets, seconds, true);
    benchPcap(file, pcap, seconds);
  }
  return 0;
}
