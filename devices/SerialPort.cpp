#include "devices/SerialPort.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

namespace traverse::devices {
namespace {

speed_t speedOf(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    default:
      return B0;
  }
}

}  // namespace

Result<SerialPort> SerialPort::open(const std::string& path, int baud) {
  const speed_t speed = speedOf(baud);
  if (speed == B0) {
    return Error::invalid("baud rate " + std::to_string(baud) + " is not one of 9600 .. 230400");
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error::io("cannot open " + path + " (" + lastSocketError() + ")");
  SerialPort port(fd);
  termios t{};
  if (tcgetattr(fd, &t) != 0)
    return Error::io(path + " is no serial line (" + lastSocketError() + ")");
  cfmakeraw(&t);  // no echo, no line editing, no CR/LF translation, 8 bits
  t.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed) != 0 || cfsetospeed(&t, speed) != 0 ||
      tcsetattr(fd, TCSANOW, &t) != 0) {
    return Error::io("cannot set " + path + " to " + std::to_string(baud) + " 8N1 (" +
                     lastSocketError() + ")");
  }
  port.discardInput();
  return port;
}

Result<std::size_t> SerialPort::read(std::uint8_t* buffer, std::size_t capacity, int timeoutMs) {
  if (!fd_.valid()) return Error::io("the serial port is closed");
  pollfd p{fd_.get(), POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0) {
    if (errno == EINTR) return std::size_t{0};
    return Error::io("serial poll failed (" + lastSocketError() + ")");
  }
  if (ready == 0) return std::size_t{0};
  const ssize_t n = ::read(fd_.get(), buffer, capacity);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return std::size_t{0};
  // 0 bytes although poll said ready, EIO, or a hang-up: the line is gone.
  return Error::io(n == 0 ? std::string("the serial line hung up")
                          : "serial read failed (" + lastSocketError() + ")");
}

Status SerialPort::write(const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  auto lastProgress = std::chrono::steady_clock::now();
  while (done < bytes.size()) {
    if (!fd_.valid()) return Error::io("the serial port is closed");
    const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      lastProgress = std::chrono::steady_clock::now();
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return Error::io("serial write failed (" + lastSocketError() + ")");
    }
    if (std::chrono::steady_clock::now() - lastProgress > std::chrono::seconds(1)) {
      return Error::io("serial write stalled for 1 s");
    }
    pollfd p{fd_.get(), POLLOUT, 0};
    (void)::poll(&p, 1, 20);
  }
  return {};
}

void SerialPort::discardInput() {
  if (fd_.valid()) (void)tcflush(fd_.get(), TCIFLUSH);
}

Status SerialPort::setDtr(bool asserted) {
  int bits = TIOCM_DTR;
  if (!fd_.valid() || ::ioctl(fd_.get(), asserted ? TIOCMBIS : TIOCMBIC, &bits) != 0) {
    return Error::unsupported("the serial line has no DTR line to switch (" + lastSocketError() +
                              ")");
  }
  return {};
}

}  // namespace traverse::devices
