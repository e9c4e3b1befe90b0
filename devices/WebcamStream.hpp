#pragma once
// A network camera on 127.0.0.1, the webcam emulator for URL sources: Motion-JPEG over HTTP
// (one response of type multipart/x-mixed-replace, a JPEG per part: what IP cameras and
// mjpg-streamer serve, and what OpenCV's FFmpeg backend reads from http://HOST:PORT/), the
// frames of a recording's camera topic (loadCameraFrames) at their rate. The camera runs on
// whether watched or not: frame k is due at k / rate s after the start, and a client that
// connects late gets the frame due then. One client at a time (a second waits until the
// first hangs up, which is noticed within a frame even while silent).
// Misbehaving: silent for a while (nothing sent, the connection kept: a stalled camera),
// the link closed for a while (the client hung up on, and every new one until it is over:
// unplugged). Runs on the calling thread until the frames (or `duration`) end, or stop().
#include <cstdint>
#include <functional>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/Udp.hpp"  // Endpoint
#include "devices/WebcamVideo.hpp"

namespace traverse::devices {

struct WebcamStreamSettings {
  Endpoint at{"127.0.0.1", 8080};  // port 0: ephemeral (see `ready`); 127.0.0.0/8 only
  double silentAt = -1.0;          // [s] after the start; negative: never
  double silentFor = 0.0;          // [s]
  double closeAt = -1.0;           // [s] after the start; negative: never
  double closeFor = 0.0;           // [s]
  double duration = 0.0;           // [s] of frames to serve; 0: all (with loop: until stop())
  bool loop = false;               // after the last frame, the first again (a soak's camera)
  std::function<bool()> stop;
  std::function<void(std::uint16_t port)> ready;  // called once listening
  Status validate() const;
};

struct WebcamStreamReport {
  std::size_t framesSent = 0, clients = 0, refused = 0, silenced = 0;
  double seconds = 0.0;
};

Result<WebcamStreamReport> runWebcamStream(const CameraFrames& frames,
                                           const WebcamStreamSettings& settings,
                                           const Progress& progress = Progress::none());

}  // namespace traverse::devices
