#include "devices/Udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace traverse::devices {
namespace {

std::string lastError() { return std::strerror(errno); }

bool toAddress(const Endpoint& e, sockaddr_in& out) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(e.port);
  return inet_pton(AF_INET, e.host.c_str(), &out.sin_addr) == 1;
}

}  // namespace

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
  if (!toAddress(e, a)) {
    return Error::invalid("'" + e.host + "' is not a dotted IPv4 address");
  }
  return e;
}

bool isLoopback(const std::string& host) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

Result<UdpReceiver> UdpReceiver::bind(const Endpoint& at, int receiveBuffer) {
  sockaddr_in addr{};
  if (!toAddress(at, addr)) return Error::invalid("'" + at.host + "' is not an IPv4 address");
  UdpReceiver r;
  r.fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (r.fd_ < 0) return Error::io("cannot open a UDP socket (" + lastError() + ")");
  const int one = 1;
  setsockopt(r.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  // SO_RCVBUFFORCE passes rmem_max with CAP_NET_ADMIN; otherwise SO_RCVBUF is capped there.
  if (setsockopt(r.fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receiveBuffer, sizeof receiveBuffer) != 0) {
    setsockopt(r.fd_, SOL_SOCKET, SO_RCVBUF, &receiveBuffer, sizeof receiveBuffer);
  }
  socklen_t len = sizeof r.buffer_;
  getsockopt(r.fd_, SOL_SOCKET, SO_RCVBUF, &r.buffer_, &len);
  if (setsockopt(r.fd_, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) != 0 ||
      setsockopt(r.fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
    return Error::io("cannot enable kernel timestamps and drop counts on a UDP socket (" +
                     lastError() + ")");
  }
  if (::bind(r.fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return Error::io("cannot listen on " + at.text() + " (" + lastError() + ")");
  }
  sockaddr_in bound{};
  socklen_t blen = sizeof bound;
  getsockname(r.fd_, reinterpret_cast<sockaddr*>(&bound), &blen);
  r.port_ = ntohs(bound.sin_port);
  return r;
}

UdpReceiver::UdpReceiver(UdpReceiver&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), port_(o.port_), buffer_(o.buffer_) {}
UdpReceiver& UdpReceiver::operator=(UdpReceiver&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    port_ = o.port_;
    buffer_ = o.buffer_;
  }
  return *this;
}
UdpReceiver::~UdpReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

Result<Datagram> UdpReceiver::receive(std::uint8_t* buffer, std::size_t capacity, int timeoutMs) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0) {
    if (errno == EINTR) return Datagram{};
    return Error::io("waiting for UDP packets failed (" + lastError() + ")");
  }
  if (ready == 0) return Datagram{};
  iovec iov{buffer, capacity};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr m{};
  m.msg_iov = &iov;
  m.msg_iovlen = 1;
  m.msg_control = control;
  m.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &m, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return Datagram{};
    return Error::io("receiving a UDP packet failed (" + lastError() + ")");
  }
  Datagram d;
  d.size = static_cast<std::size_t>(n);
  d.truncated = (m.msg_flags & MSG_TRUNC) != 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&m); c != nullptr; c = CMSG_NXTHDR(&m, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      d.arrival = static_cast<double>(tv.tv_sec) + tv.tv_usec * 1e-6;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&d.kernelDrops, CMSG_DATA(c), sizeof d.kernelDrops);
    }
  }
  if (d.arrival == 0.0) {  // no timestamp from the kernel: the host clock now
    timeval tv{};
    gettimeofday(&tv, nullptr);
    d.arrival = static_cast<double>(tv.tv_sec) + tv.tv_usec * 1e-6;
  }
  return d;
}

Result<UdpSender> UdpSender::open(const Endpoint& to) {
  if (!isLoopback(to.host)) {
    return Error::invalid("emulators send to 127.0.0.1 only, not to '" + to.host + "'");
  }
  UdpSender s;
  s.to_ = to;
  s.fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s.fd_ < 0) return Error::io("cannot open a UDP socket (" + lastError() + ")");
  sockaddr_in addr{};
  toAddress(to, addr);
  if (::connect(s.fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return Error::io("cannot address " + to.text() + " (" + lastError() + ")");
  }
  return s;
}

UdpSender::UdpSender(UdpSender&& o) noexcept : fd_(std::exchange(o.fd_, -1)), to_(o.to_) {}
UdpSender& UdpSender::operator=(UdpSender&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    to_ = o.to_;
  }
  return *this;
}
UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

Status UdpSender::send(const std::uint8_t* data, std::size_t size) {
  const ssize_t n = ::send(fd_, data, size, 0);
  // Nobody listening yet (ECONNREFUSED from an earlier datagram's ICMP) is not an error for
  // a device: it keeps sending as a real sensor does.
  if (n < 0 && errno != ECONNREFUSED) {
    return Error::io("sending to " + to_.text() + " failed (" + lastError() + ")");
  }
  return {};
}

}  // namespace traverse::devices
