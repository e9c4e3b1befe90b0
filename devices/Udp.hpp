#pragma once
// UDP over IPv4 with POSIX sockets, for the drivers and emulators.
//
// UdpReceiver binds HOST:PORT with a large receive buffer (the ROS driver keeps the kernel's
// default, ~200 kB, which holds a tenth of a second of dual-return VLP-16 and drops under
// load), and returns each datagram with its kernel arrival time (SO_TIMESTAMP) and the
// kernel's count of datagrams dropped on this socket because its buffer was full
// (SO_RXQ_OVFL). UdpSender sends to 127.0.0.1 only: emulators and tests never put a packet
// on a real network (a non-loopback destination is refused).
// One thread per object; receive() blocks at most its timeout.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/Result.hpp"
#include "devices/Socket.hpp"

namespace traverse::devices {

struct Datagram {
  std::size_t size = 0;         // bytes received (the buffer holds min(size, capacity))
  bool truncated = false;       // the datagram was longer than the buffer
  double arrival = 0.0;         // [s since 1970] kernel arrival time (SO_TIMESTAMP)
  std::uint32_t kernelDrops = 0;  // cumulative drops of this socket (SO_RXQ_OVFL)
};

class UdpReceiver {
 public:
  // Binds; `receiveBuffer` [bytes] is asked for (SO_RCVBUFFORCE, then SO_RCVBUF up to the
  // system's rmem_max). Port 0 binds an ephemeral port (see port()). The port is this
  // socket's alone (no SO_REUSEADDR): a port another socket holds is an Io error, "port N on
  // HOST is held by another program (...)".
  static Result<UdpReceiver> bind(const Endpoint& at, int receiveBuffer = 8 << 20);

  // Waits up to `timeoutMs` for a datagram. On timeout the Datagram has arrival 0; an Io
  // error when the socket fails.
  Result<Datagram> receive(std::uint8_t* buffer, std::size_t capacity, int timeoutMs);

  std::uint16_t port() const { return port_; }
  int receiveBufferBytes() const { return buffer_; }  // what the kernel granted

 private:
  UdpReceiver() = default;
  SocketFd fd_;
  std::uint16_t port_ = 0;
  int buffer_ = 0;
};

class UdpSender {
 public:
  // Refuses (Invalid) a destination outside 127.0.0.0/8.
  static Result<UdpSender> open(const Endpoint& to);

  Status send(const std::uint8_t* data, std::size_t size);

 private:
  UdpSender() = default;
  SocketFd fd_;
  Endpoint to_;
};

}  // namespace traverse::devices
