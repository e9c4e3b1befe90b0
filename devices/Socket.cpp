#include "devices/Socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace traverse::devices {

Result<Endpoint> parseEndpoint(const std::string& text, std::uint16_t defaultPort) {
  Endpoint e;
  std::string portText = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    e.host = text.substr(0, colon);
    portText = text.substr(colon + 1);
  } else if (text.find('.') != std::string::npos) {
    e.host = text;
    portText.clear();
  }
  if (portText.empty()) {
    if (defaultPort == 0) return Error::invalid("'" + text + "' needs a port (HOST:PORT)");
    e.port = defaultPort;
  } else {
    char* end = nullptr;
    const long p = std::strtol(portText.c_str(), &end, 10);
    if (end == portText.c_str() || *end != '\0' || p < 0 || p > 65535) {
      return Error::invalid("'" + text + "' is not HOST:PORT with a port of 0 to 65535");
    }
    e.port = static_cast<std::uint16_t>(p);
  }
  sockaddr_in a{};
  if (!toSocketAddress(e, a)) {
    return Error::invalid("'" + e.host + "' is not a dotted IPv4 address");
  }
  return e;
}

bool isLoopback(const std::string& host) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

void SocketFd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string lastSocketError() { return std::strerror(errno); }

bool toSocketAddress(const Endpoint& e, sockaddr_in& out) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(e.port);
  return inet_pton(AF_INET, e.host.c_str(), &out.sin_addr) == 1;
}

std::uint16_t boundPort(int fd) {
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length) != 0) return 0;
  return ntohs(bound.sin_port);
}

}  // namespace traverse::devices
