#pragma once
// A VLP-16 on the loopback interface: it sends the wire bytes of a recording — a simulated
// session's bag (/velodyne_packets) or a real capture (.pcap: data packets to port 2368 and
// position packets to 8308 as captured) — to 127.0.0.1 at the pace they were recorded
// (scaled by `rate`), and can misbehave as a real device does: go silent for a while (the
// packets of that time are not sent, as when a cable is out; the sensor's clock runs on),
// send garbage datagrams, or data packets with a broken block flag.
// Destinations outside 127.0.0.0/8 are refused. Runs on the calling thread and stops by
// itself at the end of the recording, after `duration`, or when `stop()` returns true.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/Udp.hpp"

namespace traverse::devices {

struct EmulatedDatagram {
  double time = 0.0;  // [s] when the recording received it
  bool position = false;
  std::vector<std::uint8_t> bytes;
};

// Every VLP-16 datagram of FILE, in time order: a .pcap capture (UDP to ports 2368 and 8308)
// or a bag with velodyne_msgs/VelodyneScan messages (data packets only). Format error when
// the file holds none.
Result<std::vector<EmulatedDatagram>> loadVlp16Recording(const std::string& path);

struct Vlp16EmulatorSettings {
  Endpoint data{"127.0.0.1", 2368};
  int positionPort = 8308;     // on the same host; -1: position packets are not sent
  double rate = 1.0;           // 2: twice as fast as recorded
  double silentAt = -1.0;      // [s] into the stream: go silent (negative: never)
  double silentFor = 0.0;      // [s]
  std::size_t garbageEvery = 0;  // send a random datagram after every N data packets (0: never)
  std::size_t badEvery = 0;      // replace every Nth data packet by a broken one (0: never)
  double duration = 0.0;       // [s] of the recording to send; 0: all of it (repeat: until stop)
  // Send the recording again from the start when it ends, one packet interval after its last,
  // the data packets' µs stamps moved on (the sensor's clock runs on); position packets only
  // in the first play (their GPS times would repeat).
  bool repeat = false;
  double startDelay = 0.0;     // [s] to wait before the first packet
  std::uint64_t seed = 1;      // for the garbage bytes
  std::function<bool()> stop;  // polled between packets
  Status validate() const;
};

struct Vlp16EmulatorReport {
  std::size_t dataPackets = 0, positionPackets = 0;  // sent as recorded
  std::size_t silenced = 0;    // not sent while silent
  std::size_t garbage = 0, bad = 0;
  double seconds = 0.0;        // [s] wall time sending
  double worstLateness = 0.0;  // [s] the latest a packet left after its due time
};

// Moves a data packet's µs-past-hour stamp on by `shift` [µs], modulo the hour (other sizes
// are left alone).
void shiftVlp16Clock(std::vector<std::uint8_t>& packet, std::uint64_t shift);

Result<Vlp16EmulatorReport> runVlp16Emulator(const std::vector<EmulatedDatagram>& recording,
                                             const Vlp16EmulatorSettings& settings,
                                             const Progress& progress = Progress::none());

}  // namespace traverse::devices
