#pragma once
// TCP over IPv4 with POSIX sockets: a stream for drivers (SCIP 2.0 over Ethernet) and a
// one-client server for emulators, which listens on 127.0.0.0/8 only. Every wait is bounded
// by its timeout. One thread per object.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/Result.hpp"
#include "devices/Udp.hpp"

namespace traverse::devices {

class TcpStream {
 public:
  static Result<TcpStream> connect(const Endpoint& to, int timeoutMs);
  explicit TcpStream(int fd = -1) : fd_(fd) {}

  bool open() const { return fd_.valid(); }
  // Bytes read (0 after `timeoutMs` without any); an Io error when the peer closed or the
  // connection failed.
  Result<std::size_t> read(std::uint8_t* buffer, std::size_t capacity, int timeoutMs);
  Status write(const std::string& bytes);
  void close() { fd_.reset(); }

 private:
  SocketFd fd_;
};

class TcpServer {
 public:
  // Refuses (Invalid) an address outside 127.0.0.0/8. Port 0: an ephemeral one.
  static Result<TcpServer> listen(const Endpoint& at);

  // A connected client, or a closed stream after `timeoutMs`.
  Result<TcpStream> accept(int timeoutMs);
  std::uint16_t port() const { return port_; }

 private:
  TcpServer() = default;
  SocketFd fd_;
  std::uint16_t port_ = 0;
};

}  // namespace traverse::devices
