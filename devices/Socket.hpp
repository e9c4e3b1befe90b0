#pragma once
// What the TCP and UDP transports share: an IPv4 endpoint, an owned socket descriptor, and
// the small POSIX steps around them (address conversion, the port the kernel bound, errno as
// text). Plain POSIX, no threads of its own.
#include <cstdint>
#include <string>
#include <utility>

#include "core/Result.hpp"

struct sockaddr_in;

namespace traverse::devices {

struct Endpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::string text() const { return host + ":" + std::to_string(port); }
};

// "HOST:PORT" or "PORT" (host 127.0.0.1). Invalid error naming the text otherwise.
Result<Endpoint> parseEndpoint(const std::string& text, std::uint16_t defaultPort = 0);

// True for a dotted IPv4 address in 127.0.0.0/8.
bool isLoopback(const std::string& host);

// A socket descriptor closed when its owner goes; moved, never copied (-1: none).
class SocketFd {
 public:
  explicit SocketFd(int fd = -1) noexcept : fd_(fd) {}
  SocketFd(SocketFd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  SocketFd& operator=(SocketFd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  SocketFd(const SocketFd&) = delete;
  SocketFd& operator=(const SocketFd&) = delete;
  ~SocketFd() { reset(); }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void reset();  // closes it now

 private:
  int fd_ = -1;
};

// errno's text, for "... failed (reason)" messages.
std::string lastSocketError();
// `e` as a socket address; false when its host is not a dotted IPv4 address.
bool toSocketAddress(const Endpoint& e, sockaddr_in& out);
// The local port `fd` is bound to (0 if the kernel does not say).
std::uint16_t boundPort(int fd);

}  // namespace traverse::devices
