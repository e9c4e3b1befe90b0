#include "devices/Pty.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace traverse::devices {

Result<Pty> openPty(const std::string& link) {
  Pty p;
  p.master = SocketFd(posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC));
  if (!p.master.valid() || grantpt(p.master.get()) != 0 || unlockpt(p.master.get()) != 0) {
    return Error::io("cannot open a pseudo-terminal (" + lastSocketError() + ")");
  }
  char name[128];
  if (ptsname_r(p.master.get(), name, sizeof name) != 0) {
    return Error::io("no name for the pseudo-terminal (" + lastSocketError() + ")");
  }
  p.path = name;
  p.slave = SocketFd(::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  termios t{};
  if (!p.slave.valid() || tcgetattr(p.slave.get(), &t) != 0) {
    return Error::io("cannot open " + p.path + " (" + lastSocketError() + ")");
  }
  cfmakeraw(&t);
  (void)tcsetattr(p.slave.get(), TCSANOW, &t);
  (void)fcntl(p.master.get(), F_SETFL, fcntl(p.master.get(), F_GETFL) | O_NONBLOCK);
  if (!link.empty()) {
    std::error_code ec;
    std::filesystem::remove(link, ec);
    std::filesystem::create_symlink(p.path, link, ec);
    if (ec) return Error::io("cannot link " + link + " to " + p.path + " (" + ec.message() + ")");
  }
  return p;
}

void removePtyLink(const std::string& link) {
  if (link.empty()) return;
  std::error_code ec;
  std::filesystem::remove(link, ec);
}

PacedWrite writePaced(const Pty& pty, std::vector<std::uint8_t>& out, double& credit) {
  PacedWrite r;
  const auto n = std::min<std::size_t>(out.size(), static_cast<std::size_t>(std::max(0.0, credit)));
  if (n == 0) return r;
  const ssize_t w = ::write(pty.master.get(), out.data(), n);
  r.sent = w > 0 ? static_cast<std::size_t>(w) : 0;
  r.dropped = n - r.sent;
  credit -= static_cast<double>(n);
  out.erase(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
  return r;
}

}  // namespace traverse::devices
