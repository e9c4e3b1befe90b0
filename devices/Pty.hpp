#pragma once
// A pseudo-terminal pair for the serial emulators (RPLidar, pan-tilt): a driver opens the
// slave side (`path`, or a symlink to it) as it would /dev/ttyUSB0. The emulator holds the
// slave open too, raw, so nothing written to the master is echoed back as a request and the
// master never reads EIO while no driver has it open. Closing both ends is the device
// unplugged: the driver's reads fail as on a hang-up.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "devices/Socket.hpp"

namespace traverse::devices {

struct Pty {
  SocketFd master, slave;  // the master is non-blocking
  std::string path;        // the slave's name (/dev/pts/N)
};

// A new pair; `link` (non-empty) is made a symlink to the slave, replacing what was there.
Result<Pty> openPty(const std::string& link);

// Removes `link` (when non-empty) after its pty is closed.
void removePtyLink(const std::string& link);

// What one paced write did: bytes the host took, and bytes its full buffer refused (lost, as a
// real device does not wait for its reader).
struct PacedWrite {
  std::size_t sent = 0, dropped = 0;
};
// Writes the front of `out` to the master, as many bytes as `credit` (the bytes the line's baud
// rate allowed since the last write) covers, and takes them off `out` and `credit`.
PacedWrite writePaced(const Pty& pty, std::vector<std::uint8_t>& out, double& credit);

}  // namespace traverse::devices
