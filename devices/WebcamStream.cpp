#include "devices/WebcamStream.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "devices/FaultWindow.hpp"
#include "devices/Socket.hpp"  // isLoopback
#include "devices/Tcp.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kBoundary = "traverseframe";

// The HTTP response head, once the client's request has come (at most 0.5 s).
bool answer(TcpStream& client) {
  std::uint8_t request[2048];
  std::string head;
  for (int i = 0; i < 10 && head.find("\r\n\r\n") == std::string::npos; ++i) {
    auto n = client.read(request, sizeof request, 50);
    if (!n) return false;
    head.append(reinterpret_cast<const char*>(request), *n);
  }
  return client
      .write(std::string("HTTP/1.0 200 OK\r\nServer: traverse-emulate-webcam\r\n"
                         "Cache-Control: no-cache\r\nContent-Type: multipart/x-mixed-replace;"
                         "boundary=") +
             kBoundary + "\r\n\r\n")
      .ok();
}

std::string part(const std::vector<std::uint8_t>& image) {
  std::string out =
      std::string("--") + kBoundary +
      "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(image.size()) +
      "\r\n\r\n";
  out.append(image.begin(), image.end());
  out += "\r\n";
  return out;
}

}  // namespace

Status WebcamStreamSettings::validate() const {
  if (!isLoopback(at.host))
    return Error::invalid("the emulated camera listens on 127.0.0.0/8 only");
  TRAVERSE_TRY(checkFaultWindow(silentAt, silentFor, "a silence"));
  TRAVERSE_TRY(checkFaultWindow(closeAt, closeFor, "a closed link"));
  if (!(duration >= 0)) return Error::invalid("the duration must be >= 0 s");
  return {};
}

Result<WebcamStreamReport> runWebcamStream(const CameraFrames& frames,
                                           const WebcamStreamSettings& settings,
                                           const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (frames.images.empty() || !(frames.rate > 0)) return Error::invalid("no frames to serve");
  auto server = TcpServer::listen(settings.at);
  if (!server) return server.error();
  if (settings.ready) settings.ready(server->port());
  WebcamStreamReport report;
  const auto start = Clock::now();
  double end = settings.loop ? std::numeric_limits<double>::infinity()
                             : static_cast<double>(frames.images.size()) / frames.rate;
  if (settings.duration > 0) end = std::min(end, settings.duration);
  TcpStream client;
  std::size_t next = 0;  // the next frame to send
  for (;;) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (t >= end || progress.cancelled() || (settings.stop && settings.stop())) break;
    const bool closed = inFaultWindow(t, settings.closeAt, settings.closeFor);
    if (closed && client.open()) client.close();
    if (client.open()) {  // a client that hung up (also while silent) frees the camera
      std::uint8_t ignored[256];
      if (!client.read(ignored, sizeof ignored, 0)) client.close();
    }
    if (!client.open()) {
      auto c = server->accept(10);
      if (c && c->open()) {
        if (closed) {
          ++report.refused;
        } else if (answer(*c)) {
          client = std::move(*c);
          ++report.clients;
        }
      }
    }
    const auto due = static_cast<std::size_t>(std::floor(t * frames.rate));
    if (due >= next) {
      next = due + 1;
      if (inFaultWindow(t, settings.silentAt, settings.silentFor)) {
        ++report.silenced;
      } else if (client.open()) {
        if (client.write(part(frames.images[due % frames.images.size()])).ok()) {
          ++report.framesSent;
        } else {
          client.close();  // the client went away; the next one gets the frame due then
        }
      }
    }
    const double wake = static_cast<double>(next) / frames.rate;
    const double wait = std::min(wake - t, client.open() ? 0.05 : 0.0);
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace traverse::devices
