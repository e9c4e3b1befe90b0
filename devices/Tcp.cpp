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
namespace {
std::string lastError() { return std::strerror(errno); }
bool toAddress(const Endpoint& e, sockaddr_in& out) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(e.port);
  return inet_pton(AF_INET, e.host.c_str(), &out.sin_addr) == 1;
}
}  // namespace

Result<TcpStream> TcpStream::connect(const Endpoint& to, int timeoutMs) {
  sockaddr_in addr{};
  if (!toAddress(to, addr)) return Error::invalid("'" + to.host + "' is not an IPv4 address");
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return Error::io("cannot open a TCP socket (" + lastError() + ")");
  TcpStream s(fd);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    return Error::io("cannot connect to " + to.text() + " (" + lastError() + ")");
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

TcpStream::TcpStream(TcpStream&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
TcpStream& TcpStream::operator=(TcpStream&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
  }
  return *this;
}
TcpStream::~TcpStream() { close(); }
void TcpStream::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Result<std::size_t> TcpStream::read(std::uint8_t* buffer, std::size_t capacity, int timeoutMs) {
  if (fd_ < 0) return Error::io("the connection is closed");
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0 && errno != EINTR) return Error::io("waiting for data failed (" + lastError() + ")");
  if (ready <= 0) return std::size_t{0};
  const ssize_t n = ::recv(fd_, buffer, capacity, MSG_DONTWAIT);
  if (n == 0) return Error::io("the peer closed the connection");
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return Error::io("reading failed (" + lastError() + ")");
  }
  return static_cast<std::size_t>(n);
}

Status TcpStream::write(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, 1000) <= 0) return Error::io("the peer does not read");
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return Error::io("writing failed (" + lastError() + ")");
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
  if (!toAddress(at, addr)) return Error::invalid("'" + at.host + "' is not an IPv4 address");
  TcpServer s;
  s.fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s.fd_ < 0) return Error::io("cannot open a TCP socket (" + lastError() + ")");
  const int one = 1;
  setsockopt(s.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(s.fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(s.fd_, 2) != 0) {
    return Error::io("cannot listen on " + at.text() + " (" + lastError() + ")");
  }
  sockaddr_in bound{};
  socklen_t blen = sizeof bound;
  getsockname(s.fd_, reinterpret_cast<sockaddr*>(&bound), &blen);
  s.port_ = ntohs(bound.sin_port);
  return s;
}

TcpServer::TcpServer(TcpServer&& o) noexcept : fd_(std::exchange(o.fd_, -1)), port_(o.port_) {}
TcpServer& TcpServer::operator=(TcpServer&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    port_ = o.port_;
  }
  return *this;
}
TcpServer::~TcpServer() {
  if (fd_ >= 0) ::close(fd_);
}

Result<TcpStream> TcpServer::accept(int timeoutMs) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready <= 0) return TcpStream();
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return Error::io("accepting a client failed (" + lastError() + ")");
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return TcpStream(fd);
}

}  // namespace traverse::devices
