#pragma once
// The VLP-16 (and HDL-32E / VLP-32C: same ports and packet sizes) live receiver: one thread
// per socket, data packets on the data port (2368) and position packets on the position
// port (8308), each datagram queued with its kernel arrival time and the socket's kernel
// drop counter. It only moves bytes: decoding is engine/sensors' (Vlp16Decoder,
// VelodynePosition), so a live packet and a recorded one go through the same code.
// The threads poll with a 50 ms timeout and stop by themselves when stop() is called or the
// receiver is destroyed.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "core/Result.hpp"
#include "devices/BoundedQueue.hpp"
#include "devices/Udp.hpp"

namespace traverse::devices {

struct Vlp16Datagram {
  bool position = false;          // from the position port
  bool truncated = false;         // longer than 1500 bytes (cut)
  double arrival = 0.0;           // [s since 1970] kernel arrival time
  std::uint32_t kernelDrops = 0;  // cumulative drops of its socket
  std::vector<std::uint8_t> bytes;
};

struct Vlp16ReceiverSettings {
  Endpoint data{"127.0.0.1", 2368};  // where to listen; port 0: an ephemeral one
  int positionPort = 8308;           // same host; 0: ephemeral, -1: no position socket
  int receiveBuffer = 8 << 20;       // [bytes] asked of the kernel per socket
  std::size_t queueCapacity = 30000; // datagrams (~20 s of dual return at 1508/s)
};

class Vlp16Receiver {
 public:
  static Result<std::unique_ptr<Vlp16Receiver>> open(const Vlp16ReceiverSettings& settings);
  ~Vlp16Receiver();

  void start();
  void stop();

  BoundedQueue<Vlp16Datagram>& queue() { return queue_; }
  std::uint16_t dataPort() const { return data_.port(); }
  int positionPort() const { return position_ ? position_->port() : -1; }
  int receiveBufferBytes() const { return data_.receiveBufferBytes(); }
  std::size_t socketErrors() const { return errors_.load(); }

 private:
  Vlp16Receiver(UdpReceiver data, std::unique_ptr<UdpReceiver> position, std::size_t capacity);
  void loop(UdpReceiver& socket, bool position);

  UdpReceiver data_;
  std::unique_ptr<UdpReceiver> position_;
  BoundedQueue<Vlp16Datagram> queue_;
  std::atomic<bool> running_{false};
  std::atomic<std::size_t> errors_{0};
  std::vector<std::thread> threads_;
};

}  // namespace traverse::devices
