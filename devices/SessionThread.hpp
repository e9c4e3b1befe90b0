#pragma once
// A driver's receiving thread: one session (open the line, talk to the sensor, stream until
// silence, a hang-up or stop()) after another, with a pause between them, until stop().
// Sessions poll running() and return soon after it turns false; stop() waits for that.
//
//   thread_.start([this] { session(); }, std::chrono::milliseconds(200));
//   ...  while (thread_.running() && ...) read();   // inside session()
//   thread_.stop();                                 // in the driver's stop() / destructor
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

namespace traverse::devices {

class SessionThread {
 public:
  SessionThread() = default;
  ~SessionThread() { stop(); }
  SessionThread(const SessionThread&) = delete;
  SessionThread& operator=(const SessionThread&) = delete;

  // Runs `session` again and again, `pause` after each (cut short by stop()); a second start
  // while running does nothing.
  void start(std::function<void()> session, std::chrono::milliseconds pause) {
    if (running_.exchange(true)) return;
    thread_ = std::thread([this, session = std::move(session), pause] {
      while (running_) {
        session();
        const auto until = std::chrono::steady_clock::now() + pause;
        while (running_ && std::chrono::steady_clock::now() < until)
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  const std::atomic<bool>& running() const { return running_; }

 private:
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace traverse::devices
