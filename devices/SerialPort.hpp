#pragma once
// A serial line over POSIX termios (QtSerialPort's development files are not among the
// installable packages, and a tty needs no more than this): a tty opened raw at a given
// baud rate, 8 data bits, no parity, 1 stop bit, no flow control, reads that wait at most
// their timeout (poll), writes bounded in time. Works on a USB-serial adapter and on a
// pseudo-terminal's slave side alike (the emulators' case). One thread per object.
//
// The RPLidar A1's motor is switched by the adapter's DTR line; MotorControl hides that so
// a test (a pseudo-terminal has no modem lines) can put its own in.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "devices/Socket.hpp"

namespace traverse::devices {

class SerialPort {
 public:
  // Opens `path` (a tty, or a link to one) raw at `baud` 8N1; an Io error naming the path
  // when it cannot be opened or is no tty, Invalid for a baud rate termios does not know.
  static Result<SerialPort> open(const std::string& path, int baud = 115200);

  bool isOpen() const { return fd_.valid(); }
  // Bytes read (0 after `timeoutMs` without any); an Io error when the line hung up (the
  // adapter unplugged, the pseudo-terminal's master closed).
  Result<std::size_t> read(std::uint8_t* buffer, std::size_t capacity, int timeoutMs);
  // Every byte, or an Io error after 1 s without progress or on a hang-up.
  Status write(const std::vector<std::uint8_t>& bytes);
  void discardInput();  // drops what the line has buffered (tcflush)
  // The DTR modem line; Unsupported where the line has none (a pseudo-terminal).
  Status setDtr(bool asserted);
  void close() { fd_.reset(); }

 private:
  explicit SerialPort(int fd) : fd_(fd) {}
  SocketFd fd_;  // an owned descriptor, closed with the port
};

// Switches a scanner's motor.
class MotorControl {
 public:
  virtual ~MotorControl() = default;
  virtual Status setMotor(bool on) = 0;
};

// The A1's USB adapter: DTR cleared runs the motor, DTR set stops it.
class DtrMotor : public MotorControl {
 public:
  explicit DtrMotor(SerialPort& port) : port_(port) {}
  Status setMotor(bool on) override { return port_.setDtr(!on); }

 private:
  SerialPort& port_;
};

}  // namespace traverse::devices
