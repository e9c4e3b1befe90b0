#include "devices/Udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

namespace traverse::devices {
Result<UdpReceiver> UdpReceiver::bind(const Endpoint& at, int receiveBuffer) {
  sockaddr_in addr{};
  if (!toSocketAddress(at, addr)) return Error::invalid("'" + at.host + "' is not an IPv4 address");
  UdpReceiver r;
  r.fd_ = SocketFd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (!r.fd_.valid()) return Error::io("cannot open a UDP socket (" + lastSocketError() + ")");
  // No SO_REUSEADDR: with it a second program (another Traverse) could bind a port this one
  // holds, and the kernel would hand the sensor's datagrams to only one of them.
  const int one = 1;
  // SO_RCVBUFFORCE passes rmem_max with CAP_NET_ADMIN; otherwise SO_RCVBUF is capped there.
  if (setsockopt(r.fd_.get(), SOL_SOCKET, SO_RCVBUFFORCE, &receiveBuffer, sizeof receiveBuffer) != 0) {
    setsockopt(r.fd_.get(), SOL_SOCKET, SO_RCVBUF, &receiveBuffer, sizeof receiveBuffer);
  }
  socklen_t len = sizeof r.buffer_;
  getsockopt(r.fd_.get(), SOL_SOCKET, SO_RCVBUF, &r.buffer_, &len);
  if (setsockopt(r.fd_.get(), SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) != 0 ||
      setsockopt(r.fd_.get(), SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
    return Error::io("cannot enable kernel timestamps and drop counts on a UDP socket (" +
                     lastSocketError() + ")");
  }
  if (::bind(r.fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (errno == EADDRINUSE) {
      return Error::io("port " + std::to_string(at.port) + " on " + at.host +
                       " is held by another program (close it, or choose another port)");
    }
    return Error::io("cannot listen on " + at.text() + " (" + lastSocketError() + ")");
  }
  r.port_ = boundPort(r.fd_.get());
  return r;
}

Result<Datagram> UdpReceiver::receive(std::uint8_t* buffer, std::size_t capacity, int timeoutMs) {
  pollfd p{fd_.get(), POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0) {
    if (errno == EINTR) return Datagram{};
    return Error::io("waiting for UDP packets failed (" + lastSocketError() + ")");
  }
  if (ready == 0) return Datagram{};
  iovec iov{buffer, capacity};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr m{};
  m.msg_iov = &iov;
  m.msg_iovlen = 1;
  m.msg_control = control;
  m.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_.get(), &m, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return Datagram{};
    return Error::io("receiving a UDP packet failed (" + lastSocketError() + ")");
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
  s.fd_ = SocketFd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (!s.fd_.valid()) return Error::io("cannot open a UDP socket (" + lastSocketError() + ")");
  sockaddr_in addr{};
  toSocketAddress(to, addr);
  if (::connect(s.fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return Error::io("cannot address " + to.text() + " (" + lastSocketError() + ")");
  }
  return s;
}

Status UdpSender::send(const std::uint8_t* data, std::size_t size) {
  const ssize_t n = ::send(fd_.get(), data, size, 0);
  // Nobody listening yet (ECONNREFUSED from an earlier datagram's ICMP) is not an error for
  // a device: it keeps sending as a real sensor does.
  if (n < 0 && errno != ECONNREFUSED) {
    return Error::io("sending to " + to_.text() + " failed (" + lastSocketError() + ")");
  }
  return {};
}

}  // namespace traverse::devices
