#include "devices/Tcp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace traverse::devices {

Result<TcpStream> TcpStream::connect(const Endpoint& to, int timeoutMs) {
  sockaddr_in addr{};
  if (!toSocketAddress(to, addr)) return Error::invalid("'" + to.host + "' is not an IPv4 address");
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return Error::io("cannot open a TCP socket (" + lastSocketError() + ")");
  TcpStream s(fd);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    return Error::io("cannot connect to " + to.text() + " (" + lastSocketError() + ")");
  }
  pollfd p{fd, POLLOUT, 0};
  if (::poll(&p, 1, timeoutMs) <= 0) return Error::io("no answer from " + to.text());
  int err = 0;
  socklen_t len = sizeof err;
  getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err != 0) return Error::io("cannot connect to " + to.text() + " (" + std::strerror(err) + ")");
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return s;
}

Result<std::size_t> TcpStream::read(std::uint8_t* buffer, std::size_t capacity, int timeoutMs) {
  if (!fd_.valid()) return Error::io("the connection is closed");
  pollfd p{fd_.get(), POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0 && errno != EINTR) return Error::io("waiting for data failed (" + lastSocketError() + ")");
  if (ready <= 0) return std::size_t{0};
  const ssize_t n = ::recv(fd_.get(), buffer, capacity, MSG_DONTWAIT);
  if (n == 0) return Error::io("the peer closed the connection");
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return Error::io("reading failed (" + lastSocketError() + ")");
  }
  return static_cast<std::size_t>(n);
}

Status TcpStream::write(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    pollfd p{fd_.get(), POLLOUT, 0};
    if (::poll(&p, 1, 1000) <= 0) return Error::io("the peer does not read");
    const ssize_t n = ::send(fd_.get(), bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return Error::io("writing failed (" + lastSocketError() + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  return {};
}

Result<TcpServer> TcpServer::listen(const Endpoint& at) {
  if (!isLoopback(at.host)) {
    return Error::invalid("emulators listen on 127.0.0.1 only, not on '" + at.host + "'");
  }
  sockaddr_in addr{};
  if (!toSocketAddress(at, addr)) return Error::invalid("'" + at.host + "' is not an IPv4 address");
  TcpServer s;
  s.fd_ = SocketFd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!s.fd_.valid()) return Error::io("cannot open a TCP socket (" + lastSocketError() + ")");
  const int one = 1;
  setsockopt(s.fd_.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(s.fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(s.fd_.get(), 2) != 0) {
    return Error::io("cannot listen on " + at.text() + " (" + lastSocketError() + ")");
  }
  s.port_ = boundPort(s.fd_.get());
  return s;
}

Result<TcpStream> TcpServer::accept(int timeoutMs) {
  pollfd p{fd_.get(), POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready <= 0) return TcpStream();
  const int fd = ::accept4(fd_.get(), nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return Error::io("accepting a client failed (" + lastSocketError() + ")");
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return TcpStream(fd);
}

}  // namespace traverse::devices
